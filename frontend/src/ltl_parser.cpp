// Pure LTL missions (LTLMoP `parser: ltl`): a conjunction of GR(1) formulas,
// one per line or joined by `&`, with LTLMoP's `--` line between the
// assumptions and the guarantees and its macros (gr1x/structured_english.hpp).
#include <cctype>

#include "gr1x/structured_english.hpp"
#include "sentence_forms.hpp"
#include "text.hpp"

namespace gr1x {

namespace {

struct LtlToken {
  std::string text;    // "--" for the separator line
  std::size_t offset;  // in the whole text
  SourceLocation where;
};

bool is_separator(const LtlToken& t) { return t.text == "--"; }

// A parsed LTL formula; temporal operators are checked and removed when the
// top-level conjuncts become Sentences.
struct Node {
  enum class Op { Const, Prop, Not, And, Or, Implies, Iff, Always, Eventually, Next,
                  Stay, TargetStays, Follow };  // LTLMoP's macros
  Op op = Op::Const;
  bool value = true;
  std::string name;
  std::vector<Node> args;
  SourceLocation where;
  std::size_t begin = 0, end = 0;  // source offsets
  std::uint32_t depth = 1;         // nodes on the longest path to a leaf
};

// Parsing, the Node tree and everything after it recurse on nesting: past
// this many levels (parentheses, operators, chains of -> or <->) a formula is
// refused, instead of running out of stack. `&` and `|` chains are n-ary and
// do not count.
constexpr int kMaxNesting = 200;  // 1,000 overflowed 8 MiB under AddressSanitizer

class LtlParser {
 public:
  LtlParser(const std::string& text, int first_line, Mission& m, std::string file)
      : text_(text), m_(m), file_(std::move(file)) {
    tokenize(first_line);
  }

  std::vector<Sentence> run() {
    // Conjuncts are joined by `&` or by starting a new line; the separator
    // line splits them into assumptions and guarantees.
    struct Root {
      Node node;
      bool below_separator;
    };
    std::vector<Root> roots;
    bool separator = false;
    while (pos_ < tok_.size()) {
      if (is_separator(tok_[pos_])) {
        if (separator)
          fail(pos_, "a second separator line: LTLMoP's LTL has one '--' line, between the assumptions above "
                     "and the guarantees below");
        separator = true;
        ++pos_;
        continue;
      }
      roots.push_back({parse_iff(), separator});
      if (pos_ < tok_.size() && !is_separator(tok_[pos_]) && tok_[pos_].where.line == tok_[pos_ - 1].where.line)
        fail(pos_, "unexpected '" + tok_[pos_].text + "'");
    }
    std::vector<Sentence> out;
    for (const Root& r : roots) {
      std::vector<const Node*> conjuncts;
      flatten(r.node, conjuncts);
      for (const Node* c : conjuncts) {
        out.push_back(sentence(*c));
        if (separator)
          out.back().ltl_side = r.below_separator ? Sentence::LtlSide::Guarantee : Sentence::LtlSide::Assumption;
      }
    }
    return out;
  }

 private:
  [[noreturn]] void fail(std::size_t i, const std::string& message) const {
    SourceLocation where = i < tok_.size() ? tok_[i].where : (tok_.empty() ? SourceLocation{file_, 0, 0} : tok_.back().where);
    throw_input_error(where, message);
  }
  [[noreturn]] void fail(const Node& n, const std::string& message) const {
    throw_input_error(n.where, message + " in \"" + source(n) + "\"");
  }
  std::string source(const Node& n) const { return text_.substr(n.begin, n.end - n.begin); }

  // A line of dashes (and blanks, and perhaps a comment) from i.
  bool separator_line(std::size_t i) const {
    bool dash = false;
    for (; i < text_.size() && text_[i] != '\n' && text_[i] != '#'; ++i) {
      if (text_[i] == '-') dash = true;
      else if (text_[i] != ' ' && text_[i] != '\t' && text_[i] != '\r') return false;
    }
    return dash;
  }

  void tokenize(int first_line) {
    int line = first_line, col = 1;
    bool line_start = true;
    for (std::size_t i = 0; i < text_.size();) {
      const char c = text_[i];
      auto here = [&] { return SourceLocation{file_, line, col}; };
      if (c == '\n') { ++line, col = 1, ++i, line_start = true; continue; }
      if (line_start && c == '-' && separator_line(i)) {
        tok_.push_back({"--", i, here()});
        while (i < text_.size() && text_[i] != '\n' && text_[i] != '#') ++i, ++col;
        continue;
      }
      line_start = line_start && (c == ' ' || c == '\t' || c == '\r');
      if (std::isspace(static_cast<unsigned char>(c))) { ++col, ++i; continue; }
      if (c == '#') {
        while (i < text_.size() && text_[i] != '\n') ++i;
        continue;
      }
      std::size_t len = 0;
      if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
        while (i + len < text_.size() &&
               (std::isalnum(static_cast<unsigned char>(text_[i + len])) || text_[i + len] == '_' || text_[i + len] == '.'))
          ++len;
      } else {
        for (const char* op : {"<->", "->", "[]", "<>", "!", "&", "|", "(", ")"}) {
          if (text_.compare(i, std::char_traits<char>::length(op), op) == 0) {
            len = std::char_traits<char>::length(op);
            break;
          }
        }
        if (len == 0)
          throw_input_error(here(), "unexpected character " + text::describe_character(text_, i) + " in LTL");
      }
      tok_.push_back({text_.substr(i, len), i, here()});
      i += len;
      col += static_cast<int>(len);
    }
  }

  bool is(const char* t) const { return pos_ < tok_.size() && tok_[pos_].text == t; }
  Node make(Node::Op op, std::size_t first_token) const {
    Node n;
    n.op = op;
    n.where = tok_[first_token].where;
    n.begin = tok_[first_token].offset;
    return n;
  }
  void finish(Node& n) const { n.end = tok_[pos_ - 1].offset + tok_[pos_ - 1].text.size(); }

  Node binary(Node::Op op, Node lhs, Node rhs) const {
    Node n;
    n.op = op;
    n.where = lhs.where;
    n.begin = lhs.begin;
    n.end = rhs.end;
    n.args.push_back(std::move(lhs));
    n.args.push_back(std::move(rhs));
    set_depth(n);
    return n;
  }
  // A chain `a op b op c …` as one node with every operand.
  Node chain(Node::Op op, std::vector<Node> operands) const {
    if (operands.size() == 1) return std::move(operands[0]);
    Node n;
    n.op = op;
    n.where = operands.front().where;
    n.begin = operands.front().begin;
    n.end = operands.back().end;
    n.args = std::move(operands);
    set_depth(n);
    return n;
  }
  void set_depth(Node& n) const {
    std::uint32_t d = 0;
    for (const Node& a : n.args) d = std::max(d, a.depth);
    n.depth = d + 1;
    if (n.depth > kMaxNesting)
      throw_input_error(n.where, "formula nested more than " + std::to_string(kMaxNesting) + " levels deep");
  }
  // Counts the parser's own recursion (parentheses add none to the tree).
  struct Nesting {
    LtlParser& p;
    explicit Nesting(LtlParser& parser) : p(parser) {
      if (++p.nesting_ > kMaxNesting)
        p.fail(p.pos_, "formula nested more than " + std::to_string(kMaxNesting) + " levels deep");
    }
    ~Nesting() { --p.nesting_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;
  };
  int nesting_ = 0;

  Node parse_iff() {
    Node lhs = parse_implies();
    while (is("<->")) {
      ++pos_;
      lhs = binary(Node::Op::Iff, std::move(lhs), parse_implies());
    }
    return lhs;
  }
  Node parse_implies() {
    Node lhs = parse_or();
    if (!is("->")) return lhs;
    ++pos_;
    const Nesting level(*this);  // `a -> b -> …` nests to the right
    return binary(Node::Op::Implies, std::move(lhs), parse_implies());
  }
  Node parse_or() {
    std::vector<Node> operands;
    operands.push_back(parse_and());
    while (is("|")) {
      ++pos_;
      operands.push_back(parse_and());
    }
    return chain(Node::Op::Or, std::move(operands));
  }
  Node parse_and() {
    std::vector<Node> operands;
    operands.push_back(parse_unary());
    while (is("&")) {
      ++pos_;
      operands.push_back(parse_unary());
    }
    return chain(Node::Op::And, std::move(operands));
  }
  Node parse_unary() {
    const Nesting level(*this);
    if (pos_ >= tok_.size()) fail(pos_, "unexpected end of the LTL formula");
    if (is_separator(tok_[pos_])) fail(pos_, "expected a formula before the separator line");
    const std::size_t first = pos_;
    const std::string& t = tok_[pos_].text;
    if (t == "!" || t == "[]" || t == "<>") {
      ++pos_;
      Node n = make(t == "!" ? Node::Op::Not : t == "[]" ? Node::Op::Always : Node::Op::Eventually, first);
      n.args.push_back(parse_unary());
      set_depth(n);
      finish(n);
      return n;
    }
    if (t == "(") {
      ++pos_;
      Node n = parse_iff();
      if (!is(")")) fail(first, "unbalanced '('");
      ++pos_;
      n.begin = tok_[first].offset;
      finish(n);
      return n;
    }
    if (t == "next" || t == "X") {
      ++pos_;
      if (!is("(")) fail(pos_, "expected '(' after next");
      Node n = make(Node::Op::Next, first);
      n.args.push_back(parse_unary());
      set_depth(n);
      finish(n);
      return n;
    }
    if (!std::isalnum(static_cast<unsigned char>(t[0])) && t[0] != '_') fail(pos_, "unexpected '" + t + "'");
    ++pos_;
    Node n = make(Node::Op::Prop, first);
    finish(n);
    std::string name = t;
    if (name.starts_with("s.") || name.starts_with("e.")) name = name.substr(2);  // LTLMoP prefixes
    const std::string l = text::lower(name);
    if (l == "true" || l == "false") {
      n.op = Node::Op::Const;
      n.value = l == "true";
      return n;
    }
    if (name == "STAY_THERE") {
      n.op = Node::Op::Stay;
      n.name = name;
      return n;
    }
    if (name == "TARGET_IS_STATIONARY" || name == "FOLLOW_SENSOR_CONSTRAINTS") {
      n.op = name == "TARGET_IS_STATIONARY" ? Node::Op::TargetStays : Node::Op::Follow;
      n.name = name;
      declare_target_sensors(first);
      return n;
    }
    const Proposition* p = m_.find_prop(name);
    if (!p && l == "resynthesize") {  // an action even when the spec does not declare it
      m_.propositions.push_back({"resynthesize", PropKind::Action, tok_[first].where});
      p = &m_.propositions.back();
    }
    if (!p && l.size() > 3 && l.starts_with("bit") && l.find_first_not_of("0123456789", 3) == std::string::npos)
      fail(first, "'" + name + "' is one of LTLMoP's region bits; gr1x names the regions themselves: write the "
                  "region's name");
    if (!p) {
      std::string best;
      std::size_t best_distance = std::string::npos;
      for (const auto& q : m_.propositions) {
        const std::size_t d = edit_distance(name, q.name);
        if (d < best_distance) best_distance = d, best = q.name;
      }
      std::string message = "unknown proposition '" + name + "'";
      if (!best.empty() && best_distance <= 3) message += " (did you mean '" + best + "'?)";
      fail(first, message);
    }
    n.name = p->name;
    return n;
  }

  // The macros about a followed target read its region from sensors
  // sbit0… (bit0 most significant), declared here when the spec has not.
  void declare_target_sensors(std::size_t at) {
    const std::size_t regions = m_.regions.regions.size();
    if (regions == 0) fail(at, "'" + tok_[at].text + "' needs a region map (RegionFile)");
    std::size_t bits = 1;
    while ((std::size_t{1} << bits) < regions) ++bits;
    for (std::size_t i = 0; i < bits; ++i) {
      const std::string name = "sbit" + std::to_string(i);
      if (const Proposition* p = m_.find_prop(name)) {
        if (p->kind != PropKind::Sensor)
          fail(at, "'" + tok_[at].text + "' reads the target's region from sensor '" + name + "', but '" + p->name +
                       "' is " + with_article(p->kind));
        continue;
      }
      m_.propositions.push_back({name, PropKind::Sensor, tok_[at].where});
    }
  }

  void flatten(const Node& n, std::vector<const Node*>& out) {
    if (n.op == Node::Op::And) {
      for (const auto& a : n.args) flatten(a, out);
    } else {
      out.push_back(&n);
    }
  }

  Expr to_expr(const Node& n, bool next, bool liveness) const {
    Expr e;
    e.where = n.where;
    switch (n.op) {
      case Node::Op::Stay:
      case Node::Op::TargetStays:
        if (liveness) fail(n, n.name + " speaks of the next step: use it inside [](…), not in a goal");
        e.kind = n.op == Node::Op::Stay ? Expr::Kind::Stay : Expr::Kind::TargetStays;
        return e;
      case Node::Op::Follow:
        fail(n, "FOLLOW_SENSOR_CONSTRAINTS stands for whole conjuncts (how the target moves): write it on a line "
                "of its own");
      case Node::Op::Const: e.kind = n.value ? Expr::Kind::True : Expr::Kind::False; return e;
      case Node::Op::Prop: e.kind = Expr::Kind::Prop, e.name = n.name, e.next = next; return e;
      case Node::Op::Next:
        if (next) fail(n, "next() inside next() is not GR(1)");
        return to_expr(n.args[0], true, liveness);
      case Node::Op::Always:
      case Node::Op::Eventually:
        fail(n, "a temporal operator nested inside a formula is not GR(1) (use [](…) or []<>(…) at the top)");
      case Node::Op::Not: e.kind = Expr::Kind::Not; break;
      case Node::Op::And: e.kind = Expr::Kind::And; break;
      case Node::Op::Or: e.kind = Expr::Kind::Or; break;
      case Node::Op::Implies: e.kind = Expr::Kind::Implies; break;
      case Node::Op::Iff: e.kind = Expr::Kind::Iff; break;
    }
    for (const auto& a : n.args) e.args.push_back(to_expr(a, next, liveness));
    return e;
  }

  Sentence sentence(const Node& n) const {
    Sentence s;
    s.form = n.op == Node::Op::Follow ? &follow_target_form() : &ltl_conjunct_form();
    s.where = n.where;
    s.text = printable(source(n));  // a conjunct over several lines may hold comments
    if (n.op == Node::Op::Follow) return s;
    if (n.op == Node::Op::Always && n.args[0].op == Node::Op::Eventually) {
      s.ltl_part = Sentence::LtlPart::Liveness;
      s.body = to_expr(n.args[0].args[0], false, true);
    } else if (n.op == Node::Op::Always) {
      s.ltl_part = Sentence::LtlPart::Safety;
      s.body = to_expr(n.args[0], false, false);
    } else {
      s.ltl_part = Sentence::LtlPart::Init;
      s.body = to_expr(n, false, false);
    }
    return s;
  }

  const std::string& text_;
  Mission& m_;
  std::string file_;
  std::vector<LtlToken> tok_;
  std::size_t pos_ = 0;
};

}  // namespace

std::vector<Sentence> parse_ltl(const std::string& text, int first_line, Mission& mission) {
  return LtlParser(text, first_line, mission, mission.file).run();
}

}  // namespace gr1x
