// The slugsin reader (format: gr1x/slugsin.hpp); the writer is slugsin_write.cpp.
#include "gr1x/slugsin.hpp"

#include "gr1x/input_file.hpp"
#include "slugsin_format.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

namespace gr1x {

using slugsin::kInputHeader;
using slugsin::kOutputHeader;
using slugsin::quoted;

namespace {

// ---------------------------------------------------------------------------
// Sections

// Which variable occurrences a section's formulas may contain.
enum Allowed : unsigned {
  kCurrentInput = 1u,
  kCurrentOutput = 2u,
  kNextInput = 4u,
  kNextOutput = 8u,
  kAnything = 15u,
};

// The formula sections are the six parts of the spec (ir's SpecPart, in
// kSpecParts order); [INPUT] and [OUTPUT] declare the variables.

// What a section's formulas may mention.
unsigned allowed(SpecPart part) {
  switch (part) {
    case SpecPart::EnvInit: return kCurrentInput;
    case SpecPart::SysInit: return kCurrentInput | kCurrentOutput;
    case SpecPart::EnvSafety: return kCurrentInput | kCurrentOutput | kNextInput;
    default: return kAnything;
  }
}

std::string section_list() {
  std::string s = std::string(kInputHeader) + " " + kOutputHeader;
  for (SpecPart part : kSpecParts) s += std::string(" ") + slugsin_section(part);
  return s;
}

// A section header: [INPUT], [OUTPUT] or one of the parts.
struct Section {
  enum class Kind { Inputs, Outputs, Part } kind;
  SpecPart part = SpecPart::EnvInit;
};

std::optional<Section> find_section(std::string_view header) {
  if (header == kInputHeader) return Section{Section::Kind::Inputs};
  if (header == kOutputHeader) return Section{Section::Kind::Outputs};
  for (SpecPart part : kSpecParts)
    if (header == slugsin_section(part)) return Section{Section::Kind::Part, part};
  return std::nullopt;
}

// The section name without brackets, for messages.
std::string bare(SpecPart part) {
  std::string_view h = slugsin_section(part);
  return std::string(h.substr(1, h.size() - 2));
}

// ---------------------------------------------------------------------------
// Lines and tokens

struct Token {
  std::string_view text;
  int column;  // 1-based
};

struct Line {
  int number;  // 1-based
  std::string_view text;  // without the line break
  std::span<const Token> tokens;  // set by tokenize(), valid until its next call
  int end_column;  // column just after the last character before any comment
};

// ' ', '\t', '\v', '\f', '\r' (9, 11, 12, 13: not '\n', 10, which ends lines).
constexpr bool is_space(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u == ' ' || (u <= '\r' && u >= '\t' && u != '\n');
}

// is_space() as a table, for the tokenizer's inner loops.
constexpr auto kSpace = [] {
  std::array<bool, 256> t{};
  for (int c = 0; c < 256; ++c) t[static_cast<std::size_t>(c)] = is_space(static_cast<char>(c));
  return t;
}();

// Splits line.text at whitespace into `scratch` (a token starting with `#`
// starts a comment), at most `limit` tokens. One scratch array for every
// line: 530 KB of formulas are 250 k tokens, and an array of them all (or
// a vector per line) was megabytes of fresh pages.
void tokenize(Line& line, std::vector<Token>& scratch, std::size_t limit = ~std::size_t{0}) {
  scratch.clear();
  line.end_column = 1;
  const char* const begin = line.text.data();
  const char* const end = begin + line.text.size();
  const char* p = begin;
  while (p != end && scratch.size() < limit) {
    while (p != end && kSpace[static_cast<unsigned char>(*p)]) ++p;
    if (p == end || *p == '#') break;
    const char* const start = p;
    while (p != end && !kSpace[static_cast<unsigned char>(*p)]) ++p;
    scratch.push_back({std::string_view(start, std::size_t(p - start)), static_cast<int>(start - begin) + 1});
    line.end_column = static_cast<int>(p - begin) + 1;
  }
  line.tokens = scratch;
}

std::vector<Line> split_lines(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte order mark
  std::vector<Line> lines;
  int number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view content = text.substr(pos, end - pos);
    if (!content.empty() && content.back() == '\r') content.remove_suffix(1);
    lines.push_back({++number, content, {}, 1});
    pos = end + 1;
  }
  return lines;
}

bool is_operator_token(std::string_view t) {
  return t == "!" || t == "&" || t == "|" || t == "^" || t == "$" || t == "?" || t == "0" || t == "1";
}

// ---------------------------------------------------------------------------
// Reading

struct Declaration {
  std::string_view name;
  bool is_input;
};

class Reader {
 public:
  Reader(const std::string& text, const std::string& file, SlugsinParseStats* stats)
      : text_(text), file_(file), stats_(stats) {}

  Spec read() {
    spec_.name = file_;
    std::vector<Line> lines = split_lines(text_);
    std::vector<std::pair<Line*, SpecPart>> formula_lines;
    std::optional<Section> current;
    bool any_section = false;
    std::vector<Token> scratch;
    for (Line& line : lines) {
      tokenize(line, scratch, 1);
      if (line.tokens.empty()) continue;
      const bool formula = line.tokens[0].text.front() != '[' && current && current->kind == Section::Kind::Part;
      if (formula) {
        formula_lines.emplace_back(&line, current->part);
        continue;
      }
      tokenize(line, scratch);
      const Token& first = line.tokens[0];
      if (first.text.front() == '[') {
        current = find_section(first.text);
        if (!current)
          fail(line, first, "unknown section " + quoted(first.text) + ": expected one of " + section_list());
        expect_end(line, 1, "after the section header");
        any_section = true;
      } else if (!current) {
        fail(line, first, "expected a section header (one of " + section_list() + ") before the first formula");
      } else {
        declare(line, current->kind == Section::Kind::Inputs);
      }
    }
    if (!any_section)
      fail_at({file_, 1, 1}, "empty specification: expected a section header (one of " + section_list() + ")");

    for (const auto& d : declarations_)
      if (d.is_input) spec_.add_input(std::string(d.name));
    for (const auto& d : declarations_)
      if (!d.is_input) spec_.add_output(std::string(d.name));
    for (VarId v = 0; v < spec_.num_vars(); ++v) var_ids_.emplace(spec_.var_name(v), v);

    for (const auto& [line, part] : formula_lines) {
      tokenize(*line, scratch);
      const FormulaId f = parse_formula(*line, part);
      if (spec_.formulas.depth(f) > FormulaStore::kMaxDepth)
        fail(*line, line->tokens[0], spec_.formulas.depth_error(f));
      spec_.part(part).push_back(f);
      // The line as written, comments too: printable, as it may hold any bytes.
      spec_.origins(part).push_back({{file_, line->number, line->tokens[0].column}, printable(line->text)});
    }
    if (stats_) stats_->tokens = tokens_, stats_->operand_moves = moves_;
    return std::move(spec_);
  }

 private:
  [[noreturn]] void fail_at(const SourceLocation& where, const std::string& message) const {
    throw_input_error(where, message);
  }
  [[noreturn]] void fail(const Line& line, int column, const std::string& message) const {
    fail_at({file_, line.number, column}, message);
  }
  [[noreturn]] void fail(const Line& line, const Token& token, const std::string& message) const {
    fail(line, token.column, message);
  }

  void expect_end(const Line& line, std::size_t used, const char* context) const {
    if (used < line.tokens.size())
      fail(line, line.tokens[used],
           "unexpected " + quoted(line.tokens[used].text) + " " + context + ": expected the end of the line");
  }

  void declare(const Line& line, bool is_input) {
    const Token& name = line.tokens[0];
    if (!is_utf8(name.text))
      fail(line, name, "variable name " + quoted(name.text) + " is not valid UTF-8 (gr1x reads names as UTF-8)");
    if (!is_slugsin_variable_name(name.text))
      fail(line, name,
           "expected a variable name, found " + quoted(name.text) +
               " (names may not contain ' or control characters, nor be one of ! & | ^ $ ? 0 1)");
    expect_end(line, 1, "after the variable name (one variable per line)");
    const auto [it, inserted] = first_declared_.emplace(name.text, line.number);
    if (!inserted)
      fail(line, name,
           "duplicate variable " + quoted(name.text) + ": already declared on line " + std::to_string(it->second));
    declarations_.push_back({name.text, is_input});
  }

  // A `? i` or `$ N` argument: a decimal number.
  std::optional<std::uint64_t> number(std::string_view t) const {
    if (t.empty() || t.size() > 9) return std::nullopt;
    std::uint64_t n = 0;
    for (char c : t) {
      if (c < '0' || c > '9') return std::nullopt;
      n = n * 10 + static_cast<std::uint64_t>(c - '0');
    }
    return n;
  }

  // A variable token: its id and prime, looked up once per distinct text
  // (the map and the checks below were a third of the parse).
  FormulaId variable(const Line& line, const Token& token, SpecPart section) {
    if (const SeenToken* seen = find_seen(token.text)) {
      const VarId v = seen->var;
      const bool primed = seen->primed;
      const bool input = spec_.is_input(v);
      const unsigned kind = primed ? (input ? kNextInput : kNextOutput) : (input ? kCurrentInput : kCurrentOutput);
      if (allowed(section) & kind) return var_formula_[2 * std::size_t(v) + primed];
    }
    std::string_view name = token.text;
    const bool primed = name.back() == '\'';
    if (primed) name.remove_suffix(1);
    if (name.empty()) fail(line, token, "expected a variable name before the prime '");
    if (name.back() == '\'')
      fail(line, token, "expected at most one prime after " + quoted(name.substr(0, name.find('\''))));
    const auto it = var_ids_.find(name);
    if (it == var_ids_.end())
      fail(line, token,
           "undeclared variable " + quoted(name) +
               ": expected an operator (! & | ^ $ ?), a constant (0 1) or a variable declared in [INPUT] or [OUTPUT]");
    const VarId v = it->second;
    const bool input = spec_.is_input(v);
    const unsigned kind = primed ? (input ? kNextInput : kNextOutput) : (input ? kCurrentInput : kCurrentOutput);
    if (!(allowed(section) & kind)) {
      const std::string what =
          (primed ? "the next value of " : "") + std::string(input ? "input " : "output ") + quoted(name);
      std::string rule;
      if (allowed(section) == kCurrentInput)
        rule = bare(section) + " may only mention current inputs";
      else if (!(allowed(section) & (kNextInput | kNextOutput)))
        rule = bare(section) + " may not mention next values (primed variables)";
      else
        rule = bare(section) + " may not mention the next value of an output";
      fail(line, token, rule + ", found " + what);
    }
    if (var_formula_.empty()) var_formula_.assign(2 * spec_.num_vars(), FormulaStore::kFalse);
    FormulaId& f = var_formula_[2 * std::size_t(v) + primed];
    if (f == FormulaStore::kFalse) f = spec_.formulas.var(v, primed);
    add_seen(token.text, v, primed);
    return f;
  }

  // An operator, or a `$` block, waiting for its operands. Fixed size, so
  // that deep nesting costs no allocation per level.
  struct Frame {
    char op;  // '!', '&', '|', '^' or '$'
    Token token;  // the operator, for messages
    std::uint64_t needed;  // operands (or `$` elements) still to come
    FormulaId first = 0;  // binary operators: the first operand, once read
  };
  // The elements of an open `$` block; blocks nest with their frames.
  struct Scope {
    Token token;
    std::vector<FormulaId> elements;
  };

  // Chains of `&` (or `|`), which writers emit as `& & & … a b c d` (left
  // deep) or `& a & b & c d` (right deep) for long conjunctions, are
  // collected into one operand list and made one n-ary node when something
  // else takes them: building each binary step would flatten, sort and hash
  // every prefix of the chain again, quadratic in its length (a 20,000-clause
  // one-hot constraint took seconds). Operands travelling up the stack are
  // store ids, or kPending | i for lists_[i]. When two lists meet, the
  // shorter joins the longer, so an operand moves O(log n) times at most and
  // a chain of either shape costs linear time (the n-ary node sorts its
  // operands, so their order in the list does not matter).
  static constexpr FormulaId kPending = FormulaId{1} << 31;
  struct PendingList {
    char op;
    std::vector<FormulaId> operands;
  };
  std::vector<PendingList> lists_;
  std::vector<std::size_t> free_lists_;

  FormulaId materialize(FormulaId v) {
    if (!(v & kPending)) return v;
    const std::size_t i = v & ~kPending;
    PendingList& l = lists_[i];
    const FormulaId f = l.op == '&' ? spec_.formulas.conj(l.operands) : spec_.formulas.disj(l.operands);
    l.operands.clear();
    free_lists_.push_back(i);
    return f;
  }
  // The pending list of `op` that v is, if it is one.
  std::optional<std::size_t> list_of(char op, FormulaId v) const {
    if ((v & kPending) && lists_[v & ~kPending].op == op) return v & ~kPending;
    return std::nullopt;
  }
  std::size_t new_list(char op) {
    std::size_t i;
    if (!free_lists_.empty()) {
      i = free_lists_.back();
      free_lists_.pop_back();
    } else {
      i = lists_.size();
      lists_.emplace_back();
    }
    lists_[i].op = op;
    return i;
  }
  // `first op last` for op & or |, as a pending list.
  FormulaId chain(char op, FormulaId first, FormulaId last) {
    const auto a = list_of(op, first), b = list_of(op, last);
    std::size_t i;
    if (a && b) {
      // The shorter list joins the longer.
      const bool a_longer = lists_[*a].operands.size() >= lists_[*b].operands.size();
      i = a_longer ? *a : *b;
      const std::size_t other = a_longer ? *b : *a;
      auto& into = lists_[i].operands;
      auto& from = lists_[other].operands;
      into.insert(into.end(), from.begin(), from.end());
      moves_ += from.size();
      from.clear();
      free_lists_.push_back(other);
    } else if (a || b) {
      i = a ? *a : *b;
      const FormulaId operand = materialize(a ? last : first);
      lists_[i].operands.push_back(operand);
      ++moves_;
    } else {
      const FormulaId x = materialize(first), y = materialize(last);
      i = new_list(op);
      lists_[i].operands.push_back(x);
      lists_[i].operands.push_back(y);
      moves_ += 2;
    }
    return kPending | static_cast<FormulaId>(i);
  }

  FormulaId combine(char op, FormulaId first, FormulaId last) {
    auto& s = spec_.formulas;
    switch (op) {
      case '!': {
        // Memoised: `! x'` recurs thousands of times, and negate() hashes.
        const FormulaId f = materialize(last);
        if (f >= negation_.size()) negation_.resize(std::size_t(f) + 1024, FormulaStore::kFalse);
        if (negation_[f] == FormulaStore::kFalse) negation_[f] = s.negate(f);
        return negation_[f];
      }
      case '&':
      case '|': return chain(op, first, last);
      case '^': return s.exclusive_or(materialize(first), materialize(last));
      default: return last;  // '$': the last element
    }
  }

  // Parses one line with an explicit stack: prefix notation is read token by
  // token, and each completed operand is handed to the innermost open
  // operator.
  FormulaId parse_formula(const Line& line, SpecPart section) {
    const auto& tokens = line.tokens;
    tokens_ += tokens.size();
    // Kept between lines (no allocation per line); empty at every start, as
    // a line either completes its formula or throws.
    std::vector<Frame>& stack = stack_;
    std::vector<Scope>& scopes = scopes_;
    stack.clear();
    scopes.clear();
    std::size_t i = 0;
    auto argument = [&](const Token& op, const char* what) -> const Token& {
      if (i >= tokens.size())
        fail(line, line.end_column,
             std::string("expected ") + what + " after " + quoted(op.text) + ", found the end of the line");
      return tokens[i++];
    };
    while (true) {
      if (i >= tokens.size()) {
        // The line ended inside an operator (the stack is not empty here).
        const Frame& top = stack.back();
        std::string which;
        if (top.op == '$') {
          const std::size_t done = scopes.back().elements.size();
          which = "element f" + std::to_string(done) + " of " + quoted("$ " + std::to_string(done + top.needed));
        } else {
          which = std::string(top.op == '!'     ? "the operand"
                              : top.needed == 2 ? "the first operand"
                                                : "the second operand") +
                  " of " + quoted(top.token.text);
        }
        fail(line, line.end_column,
             "expected " + which + " (column " + std::to_string(top.token.column) + "), found the end of the line");
      }
      const Token& tok = tokens[i++];
      const std::string_view t = tok.text;
      // The operators, `$`, `?` and the constants are one character; most
      // tokens are variables: one test sends them on.
      const char c = t.size() == 1 ? t[0] : '\0';
      std::optional<FormulaId> value;
      if (c == '\0') {
        value = variable(line, tok, section);
      } else if (c == '!' || c == '&' || c == '|' || c == '^') {
        stack.push_back({t[0], tok, t == "!" ? 1u : 2u});
      } else if (c == '$') {
        const Token& count = argument(tok, "the number of shared subformulas");
        const auto n = number(count.text);
        const std::size_t remaining = tokens.size() - i;
        if (!n || *n == 0 || *n > remaining)
          fail(line, count,
               "expected the number of shared subformulas after '$' (at least 1, at most the " +
                   std::to_string(remaining) + " tokens left on the line), found " + quoted(count.text));
        stack.push_back({'$', tok, *n});
        scopes.push_back({tok, {}});
        scopes.back().elements.reserve(static_cast<std::size_t>(*n));
      } else if (c == '?') {
        const Token& index = argument(tok, "the index of a shared subformula");
        if (scopes.empty()) fail(line, tok, "'?' outside a '$' block: expected '$ N' before it on the line");
        const Scope& scope = scopes.back();
        const auto n = number(index.text);
        const std::size_t defined = scope.elements.size();
        // Built only for a message: a `?` is a third of a large spec's tokens.
        auto block = [&] { return "the '$' block at column " + std::to_string(scope.token.column); };
        if (defined == 0) fail(line, tok, "'?' before any shared subformula of " + block() + " is complete");
        if (!n || *n >= defined)
          fail(line, index,
               "expected the index of a completed shared subformula (0.." + std::to_string(defined - 1) + ") of " +
                   block() + ", found " + quoted(index.text));
        value = scope.elements[static_cast<std::size_t>(*n)];
      } else if (c == '1' || c == '0') {
        value = spec_.formulas.constant(c == '1');
      } else {
        value = variable(line, tok, section);
      }
      // Hand the completed operand up through every operator it completes.
      while (value) {
        if (stack.empty()) {
          expect_end(line, i, "after the end of the formula");
          return materialize(*value);
        }
        Frame& top = stack.back();
        // Shared elements are referenced by `?`: they must be store ids.
        if (top.op == '$') *value = materialize(*value);
        if (top.op == '$') scopes.back().elements.push_back(*value);
        if (--top.needed > 0) {
          if (top.op != '$') top.first = *value;
          break;
        }
        value = combine(top.op, top.first, *value);
        if (top.op == '$') scopes.pop_back();
        stack.pop_back();
      }
    }
  }

  const std::string& text_;
  const std::string& file_;
  SlugsinParseStats* stats_;
  std::size_t tokens_ = 0, moves_ = 0;  // for stats_
  Spec spec_;
  std::vector<Declaration> declarations_;
  std::map<std::string_view, int> first_declared_;  // name → line
  std::map<std::string, VarId, std::less<>> var_ids_;
  // Token text → (variable, primed): open addressing on FNV-1a, at most
  // half full (names are short; std::unordered_map's hash and buckets were
  // most of a lookup).
  struct SeenToken {
    std::string_view text;  // empty: a free slot
    VarId var = 0;
    bool primed = false;
  };
  std::vector<SeenToken> seen_;
  std::size_t seen_count_ = 0;
  static std::size_t name_hash(std::string_view s) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
  const SeenToken* find_seen(std::string_view text) const {
    if (seen_.empty()) return nullptr;
    const std::size_t mask = seen_.size() - 1;
    for (std::size_t i = name_hash(text) & mask;; i = (i + 1) & mask) {
      const SeenToken& e = seen_[i];
      if (e.text.empty()) return nullptr;
      if (e.text == text) return &e;
    }
  }
  void add_seen(std::string_view text, VarId v, bool primed) {
    if (2 * (seen_count_ + 1) > seen_.size()) {
      std::vector<SeenToken> old(std::max<std::size_t>(64, 2 * seen_.size()));
      old.swap(seen_);
      seen_count_ = 0;
      for (const SeenToken& e : old)
        if (!e.text.empty()) add_seen(e.text, e.var, e.primed);
    }
    const std::size_t mask = seen_.size() - 1;
    std::size_t i = name_hash(text) & mask;
    while (!seen_[i].text.empty()) i = (i + 1) & mask;
    seen_[i] = {text, v, primed};
    ++seen_count_;
  }
  std::vector<Frame> stack_;  // parse_formula()'s
  std::vector<Scope> scopes_;
  std::vector<FormulaId> negation_;  // f → negate(f), kFalse until asked
  std::vector<FormulaId> var_formula_;  // 2v + primed → the store's node, kFalse until made
};

}  // namespace

bool is_slugsin_variable_name(std::string_view name) {
  if (name.empty() || name.front() == '#' || name.front() == '[' || is_operator_token(name)) return false;
  for (char c : name)
    if (c == '\'' || static_cast<unsigned char>(c) < 0x20 || c == 0x7F || c == ' ') return false;
  return is_utf8(name);
}

Spec parse_slugsin(const std::string& text, const std::string& file, SlugsinParseStats* stats) {
  return Reader(text, file, stats).read();
}

Spec read_slugsin_file(const std::string& path) { return parse_slugsin(read_input_file(path, "slugsin file"), path); }

}  // namespace gr1x
