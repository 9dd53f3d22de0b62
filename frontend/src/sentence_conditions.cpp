// Words, names and conditions of a Structured English sentence: the
// tokenizer, the name lookups with their "did you mean" suggestions, and the
// expression parser (`you are sensing s and not t`, `any G`, `start of p`, …).
#include <algorithm>
#include <cctype>

#include "sentence_parser.hpp"
#include "text.hpp"

namespace gr1x {

using text::lower;

std::vector<Token> tokenize(const std::string& line, const SourceLocation& where) {
  std::vector<Token> out;
  const auto word_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (std::size_t i = 0; i < line.size();) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
      ++i;
    } else if (c < 0x80 && word_char(line[i])) {
      std::size_t j = i;
      while (j < line.size() && static_cast<unsigned char>(line[j]) < 0x80 && word_char(line[j])) ++j;
      out.push_back({line.substr(i, j - i), static_cast<int>(i) + 1});
      i = j;
    } else if (c == '(' || c == ')' || c == ',') {
      out.push_back({std::string(1, line[i]), static_cast<int>(i) + 1});
      ++i;
    } else if (c == '.' && i + 1 == line.size()) {
      ++i;  // a final full stop
    } else {
      SourceLocation loc = where;
      loc.column = static_cast<int>(i) + 1;
      throw_input_error(loc, "unexpected character " + text::describe_character(line, i) + " in \"" +
                                 text::trim(line) + "\"");
    }
  }
  return out;
}

SentenceParser::SentenceParser(Mission& mission, std::string text, SourceLocation where, std::vector<Token> tokens)
    : m_(mission), text_(std::move(text)), where_(std::move(where)), tok_(std::move(tokens)) {
  for (const auto& t : tok_) w_.push_back(lower(t.text));
}

SentenceParser::Nesting::Nesting(SentenceParser& parser) : p(parser) {
  if (++p.nesting_ > kMaxNesting)
    throw_input_error(p.loc(p.pos_), "condition nested more than " + std::to_string(kMaxNesting) + " levels deep");
}

const std::string& SentenceParser::word(std::size_t i) const {
  static const std::string none;
  return i < w_.size() ? w_[i] : none;
}

bool SentenceParser::at(std::size_t i, std::initializer_list<const char*> seq) const {
  for (const char* s : seq)
    if (word(i++) != s) return false;
  return true;
}

std::size_t SentenceParser::find(std::size_t b, std::size_t e, std::initializer_list<const char*> seq) const {
  int depth = 0;
  for (std::size_t i = b; i < e; ++i) {
    if (w_[i] == "(") ++depth;
    if (w_[i] == ")") --depth;
    if (depth == 0 && at(i, seq) && i + seq.size() <= e) return i;
  }
  return std::string::npos;
}

bool SentenceParser::is_subject(std::size_t i) const {
  if (i >= w_.size()) return false;
  if (w_[i] == "you" || w_[i] == "robot") return true;
  return w_[i] == "the" && word(i + 1) == "robot";
}

SourceLocation SentenceParser::loc(std::size_t i) const {
  SourceLocation l = where_;
  if (i < tok_.size()) {
    l.column = tok_[i].column;
  } else if (!tok_.empty()) {  // past the last word: just after it
    l.column = tok_.back().column + static_cast<int>(tok_.back().text.size());
  }
  return l;
}

void SentenceParser::fail(std::size_t at, const std::string& message) const { fail_at(loc(at), message); }

void SentenceParser::fail_at(const SourceLocation& where, const std::string& message) const {
  throw_input_error(where, message + " in \"" + text_ + "\"");
}

Sentence SentenceParser::make(const SentenceForm& form) const {
  Sentence s;
  s.form = &form;
  s.where = where_;
  s.text = text_;
  return s;
}

// ------------------------------------------------------------ names

std::vector<std::string> SentenceParser::name_list(std::size_t b, std::size_t e) const {
  std::vector<std::string> out;
  bool want_name = true;
  for (std::size_t i = b; i < e; ++i) {
    if (w_[i] == "," || w_[i] == "and") {
      if (want_name) fail(i, "expected a name before '" + tok_[i].text + "'");
      want_name = true;
      continue;
    }
    if (!want_name) fail(i, "expected ',' between names");
    if (!std::isalnum(static_cast<unsigned char>(tok_[i].text[0])) && tok_[i].text[0] != '_')
      fail(i, "expected a name, got '" + tok_[i].text + "'");
    out.push_back(tok_[i].text);
    want_name = false;
  }
  if (want_name) fail(e, "expected a name");
  return out;
}

const Proposition& SentenceParser::prop_at(std::size_t i, bool region) {
  if (i >= tok_.size()) fail(i, "expected a proposition");
  const std::string& name = tok_[i].text;
  if (const Proposition* p = m_.find_prop(name)) return *p;
  for (const auto& d : m_.disabled)
    if (lower(d) == w_[i]) fail(i, "proposition '" + name + "' is disabled in the .spec settings");
  if (w_[i] == "resynthesize") {  // an action even when the spec does not declare it
    m_.propositions.push_back({"resynthesize", PropKind::Action, loc(i)});
    return m_.propositions.back();
  }
  if (m_.find_group(name)) fail(i, "'" + name + "' is a group: write 'any " + name + "', 'all " + name +
                                       "' or 'each " + name + "'");
  std::string best;
  std::size_t best_distance = std::string::npos;
  auto consider = [&](const std::string& candidate) {
    const std::size_t d = edit_distance(w_[i], lower(candidate));
    if (d < best_distance) best_distance = d, best = candidate;
  };
  std::string message;
  if (region) {
    for (const auto& r : m_.regions.regions) consider(r);
    message = m_.regions.file.empty()
                  ? "region '" + name + "' is unknown: the spec names no RegionFile"
                  : "region '" + name + "' is not in the map " + m_.regions.file;
  } else {
    for (const auto& p : m_.propositions) consider(p.name);
    for (const auto& g : m_.groups) consider(g.name);
    message = "unknown proposition '" + name + "'";
  }
  if (!best.empty() && best_distance <= std::max<std::size_t>(2, name.size() / 2))
    message += " (did you mean '" + best + "'?)";
  fail(i, message);
}

const GroupDecl& SentenceParser::group_at(std::size_t i) {
  if (i >= tok_.size()) fail(i, "expected a group name");
  if (const GroupDecl* g = m_.find_group(tok_[i].text)) return *g;
  std::string message = "unknown group '" + tok_[i].text + "'";
  std::size_t best_distance = std::string::npos;
  std::string best;
  for (const auto& g : m_.groups) {
    const std::size_t d = edit_distance(w_[i], lower(g.name));
    if (d < best_distance) best_distance = d, best = g.name;
  }
  if (!best.empty() && best_distance <= 3) message += " (did you mean '" + best + "'?)";
  fail(i, message);
}

void SentenceParser::note_usage(const GroupDecl& group, PropKind usage) {
  if (group.usage_known) return;
  GroupDecl& g = m_.groups[static_cast<std::size_t>(&group - m_.groups.data())];
  g.usage = usage;
  g.usage_known = true;
}

// ------------------------------------------------------------ conditions

Expr SentenceParser::parse_expr(std::size_t b, std::size_t e) { return parse_expr(b, e, Ctx{}); }

Expr SentenceParser::parse_expr(std::size_t b, std::size_t e, Ctx ctx, const char* then) {
  if (b >= e) fail(b, "expected a condition or proposition");
  const std::size_t saved_pos = pos_, saved_end = end_;
  pos_ = b;
  end_ = e;
  Expr out = parse_or(ctx);
  if (pos_ != end_) fail(pos_, "unexpected '" + tok_[pos_].text + "'" + (then ? std::string(": expected ") + then : ""));
  pos_ = saved_pos;
  end_ = saved_end;
  return out;
}

Expr SentenceParser::parse_or(Ctx ctx) {
  Expr first = parse_and(ctx);
  if (pos_ >= end_ || w_[pos_] != "or") return first;
  Expr out;
  out.kind = Expr::Kind::Or;
  out.where = first.where;
  out.args.push_back(std::move(first));
  while (pos_ < end_ && w_[pos_] == "or" && !(ctx.operand && is_subject(pos_ + 1))) {
    ++pos_;
    out.args.push_back(parse_and(ctx));
  }
  return out.args.size() == 1 ? out.args[0] : out;
}

Expr SentenceParser::parse_and(Ctx ctx) {
  Expr first = parse_unary(ctx);
  Expr out;
  out.kind = Expr::Kind::And;
  out.where = first.where;
  out.args.push_back(std::move(first));
  while (pos_ < end_ && w_[pos_] == "and" && !(ctx.operand && is_subject(pos_ + 1))) {
    ++pos_;
    out.args.push_back(parse_unary(ctx));
  }
  return out.args.size() == 1 ? out.args[0] : out;
}

Expr SentenceParser::parse_unary(Ctx ctx) {
  const Nesting level(*this);
  if (pos_ < end_ && w_[pos_] == "not") {
    Expr out;
    out.kind = Expr::Kind::Not;
    out.where = loc(pos_);
    ++pos_;
    out.args.push_back(parse_unary(ctx));
    return out;
  }
  return parse_primary(ctx);
}

// `you are [not] sensing|activating|in`, `you were …`, `you sensed`,
// `you did not activate`, …: sets the tense of the operand.
bool SentenceParser::parse_verb_phrase(Ctx& ctx, bool& negated) {
  if (!is_subject(pos_)) return false;
  const std::size_t start = pos_;
  pos_ += w_[pos_] == "the" ? 2 : 1;
  const std::size_t window_end = end_;
  auto word_in = [&](std::size_t i) -> const std::string& {
    static const std::string none;
    return i < window_end ? w_[i] : none;
  };
  negated = false;
  const std::string& v = word_in(pos_);
  auto verb = [&](const std::string& x) {
    ctx.sensing = x == "sensing" || x == "sense";
    ctx.region = x == "in";
    return x == "sensing" || x == "activating" || x == "in" || x == "sense" || x == "activate";
  };
  if (v == "are" || v == "is" || v == "were" || v == "was") {
    ctx.next = v == "are" || v == "is";
    ++pos_;
    if (word_in(pos_) == "not") negated = true, ++pos_;
    if (!verb(word_in(pos_))) fail(pos_, "expected 'sensing', 'activating' or 'in' after '" + tok_[pos_ - 1].text + "'");
    ++pos_;
  } else if (v == "sensed" || v == "activated") {
    ctx.next = false;
    ctx.sensing = v == "sensed";
    ++pos_;
  } else if (v == "did") {
    ctx.next = false;
    ++pos_;
    if (word_in(pos_) == "not") negated = true, ++pos_;
    if (word_in(pos_) != "sense" && word_in(pos_) != "activate")
      fail(pos_, "expected 'sense' or 'activate' after 'did'");
    ctx.sensing = word_in(pos_) == "sense";
    ++pos_;
  } else if (v == "sense" || v == "activate") {
    ctx.next = true;
    ctx.sensing = v == "sense";
    ++pos_;
  } else {
    fail(start, "expected 'you are sensing|activating|in …' or 'you were …'");
  }
  if (word_in(pos_) == "the" && word_in(pos_ + 1) != "corresponding") ++pos_;  // `in the kitchen`
  ctx.operand = true;
  return true;
}

Expr SentenceParser::parse_primary(Ctx ctx) {
  if (pos_ >= end_) fail(pos_, "expected a condition or proposition");
  if (w_[pos_] == "(") {
    const std::size_t open = pos_++;
    Ctx inner = ctx;
    inner.operand = false;
    Expr e = parse_or(inner);
    if (pos_ >= end_ || w_[pos_] != ")") fail(open, "unbalanced '('");
    ++pos_;
    return e;
  }
  bool negated = false;
  const SourceLocation where = loc(pos_);
  if (parse_verb_phrase(ctx, negated)) {
    Expr operand = parse_or(ctx);
    if (!negated) return operand;
    Expr out;
    out.kind = Expr::Kind::Not;
    out.where = where;
    out.args.push_back(std::move(operand));
    return out;
  }
  return parse_atom(ctx);
}

Expr SentenceParser::parse_atom(Ctx ctx) {
  Expr out;
  out.where = loc(pos_);
  out.next = ctx.next;
  const std::string& w = w_[pos_];
  if (w == "true" || w == "false") {
    out.kind = w == "true" ? Expr::Kind::True : Expr::Kind::False;
    ++pos_;
    return out;
  }
  // Each construct below must end inside the expression's window.
  auto need = [&](std::size_t count, const char* what) {
    if (pos_ + count > end_) fail(pos_, std::string("expected ") + what + " after '" + tok_[pos_].text + "'");
  };
  if (w == "any" || w == "all" || w == "each") {
    out.kind = w == "any" ? Expr::Kind::Any : w == "all" ? Expr::Kind::All : Expr::Kind::Each;
    need(2, "a group name");
    ++pos_;
    const GroupDecl& g = group_at(pos_);
    out.name = g.name;
    if (ctx.sensing) note_usage(g, PropKind::Sensor);
    ++pos_;
    return out;
  }
  if (w == "the" && word(pos_ + 1) == "corresponding") {
    out.kind = Expr::Kind::Corresponding;
    need(3, "a group name");
    pos_ += 2;
    out.name = group_at(pos_).name;
    ++pos_;
    return out;
  }
  if ((w == "start" || w == "end") && word(pos_ + 1) == "of") {
    out.kind = w == "start" ? Expr::Kind::StartOf : Expr::Kind::EndOf;
    need(3, "a proposition");
    pos_ += 2;
    Expr p;
    p.kind = Expr::Kind::Prop;
    p.where = loc(pos_);
    p.name = prop_at(pos_, ctx.region).name;
    ++pos_;
    out.args.push_back(std::move(p));
    return out;
  }
  if (w == ")" || w == ",") fail(pos_, "unexpected '" + tok_[pos_].text + "'");
  if (w == "and" || w == "or" || w == "then" || w == "if")
    fail(pos_, "expected a proposition before '" + tok_[pos_].text + "'");
  out.kind = Expr::Kind::Prop;
  out.name = prop_at(pos_, ctx.region).name;
  ++pos_;
  return out;
}

}  // namespace gr1x
