// Structured English sentences → Mission (ASTs). Translation to formulas is
// in structured_english_translate.cpp.
#include <algorithm>
#include <cctype>
#include <optional>
#include <set>

#include "gr1x/structured_english.hpp"

namespace gr1x {

const char* to_string(PropKind kind) {
  switch (kind) {
    case PropKind::Sensor: return "sensor";
    case PropKind::Action: return "action";
    case PropKind::Custom: return "custom proposition";
    case PropKind::Region: return "region";
  }
  return "?";
}

std::string with_article(PropKind kind) {
  return std::string(kind == PropKind::Action ? "an " : "a ") + to_string(kind);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Lower-case keys under which a group name may be referred to.
std::vector<std::string> group_spellings(const std::string& name) {
  const std::string l = lower(name);
  std::vector<std::string> out = {l, l + "s", l + "es"};
  if (l.size() > 1 && l.back() == 's') out.push_back(l.substr(0, l.size() - 1));
  if (l.size() > 2 && l.ends_with("es")) out.push_back(l.substr(0, l.size() - 2));
  return out;
}

bool is_subject(const std::vector<std::string>& w, std::size_t i) {
  if (i >= w.size()) return false;
  if (w[i] == "you" || w[i] == "robot") return true;
  return w[i] == "the" && i + 1 < w.size() && w[i + 1] == "robot";
}

const std::set<std::string> kRequirementVerbs = {"visit", "go",   "do",     "stay",        "add",
                                                 "remove", "always", "infinitely", "resynthesize"};

struct Token {
  std::string text;
  int column;  // 1-based in the source line
};

// Parses one sentence. Holds the mission being built so that atoms resolve
// against its propositions and record how groups are used.
class SentenceParser {
 public:
  SentenceParser(Mission& mission, std::string text, SourceLocation where, std::vector<Token> tokens)
      : m_(mission), text_(std::move(text)), where_(std::move(where)), tok_(std::move(tokens)) {
    for (const auto& t : tok_) w_.push_back(lower(t.text));
  }

  void parse_declaration_pass();  // groups and correspondences
  void parse();                    // everything else

 private:
  struct Ctx {
    bool next = false;     // tense of bare atoms
    bool operand = false;  // inside `you are sensing …`: stop before a new subject
    bool sensing = false;  // inside `sensing …`: group usage hint
    bool region = false;   // after `in`, `visit`, `go to`: a place is expected
  };

  [[noreturn]] void fail(std::size_t at, const std::string& message) const {
    SourceLocation loc = where_;
    if (at < tok_.size()) loc.column = tok_[at].column;
    throw_input_error(loc, message + " in \"" + text_ + "\"");
  }
  const std::string& word(std::size_t i) const {
    static const std::string none;
    return i < w_.size() ? w_[i] : none;
  }
  bool at(std::size_t i, std::initializer_list<const char*> seq) const {
    for (const char* s : seq)
      if (word(i++) != s) return false;
    return true;
  }
  // First index in [b, e) where `seq` starts at paren depth 0, or npos.
  std::size_t find(std::size_t b, std::size_t e, std::initializer_list<const char*> seq) const {
    int depth = 0;
    for (std::size_t i = b; i < e; ++i) {
      if (w_[i] == "(") ++depth;
      if (w_[i] == ")") --depth;
      if (depth == 0 && at(i, seq) && i + seq.size() <= e) return i;
    }
    return std::string::npos;
  }
  SourceLocation loc(std::size_t i) const {
    SourceLocation l = where_;
    if (i < tok_.size()) l.column = tok_[i].column;
    return l;
  }

  std::vector<std::string> name_list(std::size_t b, std::size_t e) const;
  // The proposition named at token i; `region`: a place is expected there.
  const Proposition& prop_at(std::size_t i, bool region = false);
  const GroupDecl& group_at(std::size_t i);

  // The parser, the Expr tree and the translation recurse on nesting
  // (parentheses, `not`, verb phrases): past this many levels a sentence is
  // refused instead of running out of stack. `and`/`or` chains are n-ary.
  static constexpr int kMaxNesting = 200;  // as the LTL parser's
  int nesting_ = 0;
  struct Nesting {
    SentenceParser& p;
    explicit Nesting(SentenceParser& parser) : p(parser) {
      if (++p.nesting_ > kMaxNesting) {
        SourceLocation loc = p.where_;
        if (p.pos_ < p.tok_.size()) loc.column = p.tok_[p.pos_].column;
        throw_input_error(loc, "condition nested more than " + std::to_string(kMaxNesting) + " levels deep");
      }
    }
    ~Nesting() { --p.nesting_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;
  };

  Expr parse_expr(std::size_t b, std::size_t e, Ctx ctx);
  Expr parse_or(Ctx ctx);
  Expr parse_and(Ctx ctx);
  Expr parse_unary(Ctx ctx);
  Expr parse_primary(Ctx ctx);
  Expr parse_atom(Ctx ctx);
  bool parse_verb_phrase(Ctx& ctx, bool& negated);

  std::vector<Requirement> parse_requirements(std::size_t b, std::size_t e);
  Requirement parse_requirement(std::size_t b, std::size_t e, const Requirement* previous);
  Sentence make(Sentence::Kind kind) const {
    Sentence s;
    s.kind = kind;
    s.where = where_;
    s.text = text_;
    return s;
  }
  void parse_init(bool robot);

  Mission& m_;
  std::string text_;
  SourceLocation where_;
  std::vector<Token> tok_;
  std::vector<std::string> w_;
  std::size_t pos_ = 0, end_ = 0;  // the expression parser's window
};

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
  if (w_[i] == "resynthesize") {  // an action even when the spec does not declare it
    m_.propositions.push_back({"resynthesize", PropKind::Action});
    return m_.propositions.back();
  }
  if (m_.find_group(name)) fail(i, "'" + name + "' is a group: write 'any " + name + "', 'all " + name +
                                       "' or 'each " + name + "'");
  for (const auto& d : m_.disabled)
    if (lower(d) == w_[i]) fail(i, "proposition '" + name + "' is disabled in the .spec settings");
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

// ------------------------------------------------------------ expressions

Expr SentenceParser::parse_expr(std::size_t b, std::size_t e, Ctx ctx) {
  if (b >= e) fail(b, "expected a condition or proposition");
  const std::size_t saved_pos = pos_, saved_end = end_;
  pos_ = b;
  end_ = e;
  Expr out = parse_or(ctx);
  if (pos_ != end_) fail(pos_, "unexpected '" + tok_[pos_].text + "'");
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
  while (pos_ < end_ && w_[pos_] == "or" && !(ctx.operand && is_subject(w_, pos_ + 1))) {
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
  while (pos_ < end_ && w_[pos_] == "and" && !(ctx.operand && is_subject(w_, pos_ + 1))) {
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
  if (!is_subject(w_, pos_)) return false;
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
    if (ctx.sensing && !g.usage_known) {
      GroupDecl& mg = m_.groups[static_cast<std::size_t>(&g - m_.groups.data())];
      mg.usage = PropKind::Sensor;
      mg.usage_known = true;
    }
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

// ------------------------------------------------------------ requirements

std::vector<Requirement> SentenceParser::parse_requirements(std::size_t b, std::size_t e) {
  if (b >= e) fail(b, "expected a requirement (visit, do, always, stay there, …)");
  std::vector<Requirement> out;
  std::size_t start = b;
  int depth = 0;
  for (std::size_t i = b; i <= e; ++i) {
    if (i < e && w_[i] == "(") ++depth;
    if (i < e && w_[i] == ")") --depth;
    const bool split = i == e || (depth == 0 && w_[i] == "and" && kRequirementVerbs.count(word(i + 1)) &&
                                  i + 1 < e);
    if (!split) continue;
    out.push_back(parse_requirement(start, i, out.empty() ? nullptr : &out.back()));
    start = i + 1;
  }
  return out;
}

Requirement SentenceParser::parse_requirement(std::size_t b, std::size_t e, const Requirement* previous) {
  Requirement r;
  if (b >= e) fail(b, "expected a requirement");
  if (e - b == 2 && at(b, {"stay", "there"})) {
    if (previous && previous->kind == Requirement::Kind::Liveness) {
      r.kind = Requirement::Kind::StayAtGoal;
      r.body = previous->body;
    } else {
      r.kind = Requirement::Kind::Stay;
    }
    return r;
  }
  if (at(b, {"add", "to", "group"}) || at(b, {"remove", "from", "group"})) {
    r.kind = w_[b] == "add" ? Requirement::Kind::AddToGroup : Requirement::Kind::RemoveFromGroup;
    if (e != b + 4) fail(b, "expected '" + std::string(w_[b] == "add" ? "add to" : "remove from") + " group NAME'");
    r.group = group_at(b + 3).name;
    return r;
  }
  Ctx ctx;
  ctx.next = true;
  std::size_t body = b;
  if (at(b, {"visit"})) {
    r.kind = Requirement::Kind::Liveness, body = b + 1, ctx.region = true;
  } else if (at(b, {"go", "to"})) {
    r.kind = Requirement::Kind::Liveness, body = b + 2, ctx.region = true;
  } else if (at(b, {"infinitely", "often"})) {
    r.kind = Requirement::Kind::Liveness, body = b + 2;
    if (word(body) == "do") ++body;
  } else if (at(b, {"always"})) {
    body = b + 1;
    if (word(body) == "do") ++body;
  } else if (at(b, {"do"})) {
    body = b + 1;
  }
  r.body = parse_expr(body, e, ctx);
  // `visit all G` means visiting each member (regions are exclusive).
  if (r.kind == Requirement::Kind::Liveness && r.body.kind == Expr::Kind::All) {
    r.body.kind = Expr::Kind::Each;
    r.split_all = true;
  }
  return r;
}

// ------------------------------------------------------------ sentences

void SentenceParser::parse_declaration_pass() {
  if (w_.empty()) return;
  if (w_[0] == "group") {
    if (w_.size() < 4 || (w_[2] != "is" && w_[2] != "are"))
      fail(0, "expected 'Group NAME is a, b, c' or 'Group NAME is empty'");
    GroupDecl g;
    g.name = tok_[1].text;
    g.where = where_;
    g.text = text_;
    if (m_.find_group(g.name)) fail(1, "group '" + g.name + "' is declared twice");
    if (!(w_.size() == 4 && w_[3] == "empty")) {
      g.members = name_list(3, w_.size());
      std::optional<PropKind> kind;
      std::string first;
      for (std::size_t i = 3; i < w_.size(); ++i) {
        if (w_[i] == "," || w_[i] == "and") continue;
        const Proposition& p = prop_at(i);
        const PropKind k = p.kind == PropKind::Custom ? PropKind::Action : p.kind;
        if (kind && *kind != k)
          fail(i, "group '" + g.name + "' mixes kinds: '" + first + "' is " + with_article(*kind) +
                      ", '" + p.name + "' is " + with_article(p.kind));
        if (!kind) kind = k, first = p.name;
      }
      for (std::size_t i = 0; i < g.members.size(); ++i) g.members[i] = m_.find_prop(g.members[i])->name;
      g.usage = *kind;
      g.usage_known = true;
    }
    m_.groups.push_back(std::move(g));
    return;
  }
  std::size_t c = std::string::npos;
  for (std::size_t i = 0; i + 1 < w_.size(); ++i)
    if ((w_[i] == "correspond" || w_[i] == "corresponds") && w_[i + 1] == "to") c = i;
  if (c == std::string::npos) return;
  CorrespondenceDecl d;
  d.where = where_;
  d.text = text_;
  const auto left = name_list(0, c), right = name_list(c + 2, w_.size());
  const GroupDecl* gl = left.size() == 1 ? m_.find_group(left[0]) : nullptr;
  const GroupDecl* gr = right.size() == 1 ? m_.find_group(right[0]) : nullptr;
  if (gl && gr) {
    d.from = gl->name;
    d.to = gr->name;
  } else {
    if (left.size() != right.size())
      fail(c, "'" + text_ + "' pairs " + std::to_string(left.size()) + " propositions with " +
                  std::to_string(right.size()));
    std::size_t li = 0, ri = c + 2;
    for (std::size_t k = 0; k < left.size(); ++k) {
      while (w_[li] == "," || w_[li] == "and") ++li;
      while (w_[ri] == "," || w_[ri] == "and") ++ri;
      std::string a = prop_at(li).name;  // copied before the next lookup may grow the list
      std::string x = prop_at(ri).name;
      d.pairs.push_back({std::move(a), std::move(x)});
      ++li, ++ri;
    }
  }
  m_.correspondences.push_back(std::move(d));
}

void SentenceParser::parse_init(bool robot) {
  Sentence s = make(robot ? Sentence::Kind::SysInit : Sentence::Kind::EnvInit);
  std::size_t i = robot ? (w_[0] == "the" ? 3 : 2) : 2;
  if (robot && word(i) == "in") {
    ++i;
    if (word(i) == "the") ++i;
    const Proposition& p = prop_at(i, true);
    if (p.kind != PropKind::Region) fail(i, "'" + p.name + "' is " + with_article(p.kind) + ", not a region");
    s.region = p.name;
    ++i;
    if (i == w_.size()) {
      s.body.kind = Expr::Kind::True;
      m_.sentences.push_back(std::move(s));
      return;
    }
  }
  if (word(i) != "with") fail(i, robot ? "expected 'Robot starts in R [with …]' or 'Robot starts with …'"
                                       : "expected 'Environment starts with …'");
  ++i;
  if (i + 1 == w_.size() && (w_[i] == "false" || w_[i] == "true")) {
    s.init_with = w_[i] == "false" ? Sentence::InitWith::False : Sentence::InitWith::True;
    s.body.kind = Expr::Kind::True;
  } else {
    s.body = parse_expr(i, w_.size(), Ctx{});
  }
  m_.sentences.push_back(std::move(s));
}

void SentenceParser::parse() {
  if (w_.empty() || w_[0] == "group") return;
  for (std::size_t i = 0; i + 1 < w_.size(); ++i)
    if ((w_[i] == "correspond" || w_[i] == "corresponds") && w_[i + 1] == "to") return;
  for (std::size_t i = 0; i < w_.size(); ++i)
    if ((w_[i] == "between" || w_[i] == "within" || w_[i] == "near") && !m_.find_prop(tok_[i].text))
      fail(i, "the geometric locative '" + tok_[i].text +
                  "' is not supported (it needs region geometry)");

  if ((w_[0] == "env" || w_[0] == "environment") && (word(1) == "starts" || word(1) == "start"))
    return parse_init(false);
  if ((w_[0] == "robot" || w_[0] == "you") && (word(1) == "starts" || word(1) == "start"))
    return parse_init(true);
  if (at(0, {"the", "robot"}) && (word(2) == "starts" || word(2) == "start")) return parse_init(true);

  if (std::size_t i = find(0, w_.size(), {"is", "set", "on"}); i != std::string::npos) {
    Sentence s = make(Sentence::Kind::SetReset);
    if (i == 2 && w_[0] == "each") {
      // `each G is set on …`: one memory per member (a memory group).
      const GroupDecl& g = group_at(1);
      if (g.usage_known && (g.usage == PropKind::Sensor || g.usage == PropKind::Region))
        fail(1, "group '" + g.name + "' holds " + to_string(g.usage) +
                    "s; only the robot's actions and custom propositions can be set and reset");
      s.body.kind = Expr::Kind::Each;
      s.body.name = g.name;
      s.body.where = loc(0);
    } else {
      if (i != 1) fail(0, "expected 'p is set on S and reset on R' with a single proposition p");
      const Proposition& p = prop_at(0);
      if (p.kind == PropKind::Sensor || p.kind == PropKind::Region)
        fail(0, "'" + p.name + "' is " + with_article(p.kind) + "; only the robot's actions and custom "
                "propositions can be set and reset");
      s.prop = p.name;
    }
    const std::size_t r = find(i + 3, w_.size(), {"and", "reset", "on"});
    if (r == std::string::npos) fail(i, "expected 'and reset on …'");
    s.condition = parse_expr(i + 3, r, Ctx{});
    s.reset = parse_expr(r + 3, w_.size(), Ctx{});
    m_.sentences.push_back(std::move(s));
    return;
  }
  if (std::size_t i = find(0, w_.size(), {"is", "toggled", "on"}); i != std::string::npos) {
    Sentence s = make(Sentence::Kind::Toggle);
    if (i != 1) fail(0, "expected 'p is toggled on T' with a single proposition p");
    const Proposition& p = prop_at(0);
    if (p.kind == PropKind::Sensor || p.kind == PropKind::Region)
      fail(0, "'" + p.name + "' is " + with_article(p.kind) + "; only the robot's actions and custom "
              "propositions can be toggled");
    s.prop = p.name;
    s.condition = parse_expr(i + 3, w_.size(), Ctx{});
    m_.sentences.push_back(std::move(s));
    return;
  }
  if (at(0, {"after", "each", "time"})) {
    Sentence s = make(Sentence::Kind::AfterEach);
    std::size_t v = find(3, w_.size(), {","});
    std::size_t goal = v + 1;
    if (v == std::string::npos) {
      v = find(3, w_.size(), {"visit"});
      if (v == std::string::npos) v = find(3, w_.size(), {"go", "to"});
      goal = v;
    }
    if (v == std::string::npos) fail(0, "expected 'After each time C, visit R'");
    s.condition = parse_expr(3, v, Ctx{});
    auto reqs = parse_requirements(goal, w_.size());
    if (reqs.size() != 1 || reqs[0].kind != Requirement::Kind::Liveness)
      fail(goal, "expected 'visit R' or 'go to R' after 'After each time C,'");
    s.body = reqs[0].body;
    s.prop = "_after_each_" + std::to_string(m_.memory_props.size() + 1);
    m_.memory_props.push_back(s.prop);
    m_.sentences.push_back(std::move(s));
    return;
  }
  if (w_.size() > 3 && at(w_.size() - 3, {"at", "least", "once"})) {
    Sentence s = make(Sentence::Kind::AtLeastOnce);
    auto reqs = parse_requirements(0, w_.size() - 3);
    if (reqs.size() != 1 || reqs[0].kind != Requirement::Kind::Liveness)
      fail(0, "expected 'Visit R at least once'");
    s.body = reqs[0].body;
    s.prop = "_at_least_once_" + std::to_string(m_.memory_props.size() + 1);
    m_.memory_props.push_back(s.prop);
    m_.sentences.push_back(std::move(s));
    return;
  }

  // Rules: `If C then Req`, `Req unless C`, `Req if and only if C`, `Req`.
  const std::size_t then = w_[0] == "if" ? find(1, w_.size(), {"then"}) : std::string::npos;
  std::size_t iff = find(1, w_.size(), {"if", "and", "only", "if"});
  std::size_t iff_len = 4;
  if (iff == std::string::npos) iff = find(1, w_.size(), {"iff"}), iff_len = 1;
  const std::size_t unless = find(0, w_.size(), {"unless"});
  std::vector<std::string> forms;
  if (then != std::string::npos) forms.push_back("'If … then …'");
  if (iff != std::string::npos) forms.push_back("'… if and only if …'");
  if (unless != std::string::npos) forms.push_back("'… unless …'");
  if (forms.size() > 1)
    fail(0, "the sentence matches two forms, " + forms[0] + " and " + forms[1] +
                "; split it into two sentences");
  if (w_[0] == "if" && then == std::string::npos) fail(0, "expected 'then' after 'If …'");
  Sentence s = make(Sentence::Kind::Rule);
  std::size_t rb = 0, re = w_.size();
  if (forms.empty() && !kRequirementVerbs.count(w_[0]) && !m_.find_prop(tok_[0].text) &&
      !is_subject(w_, 0) && w_[0] != "not" && w_[0] != "(" && w_[0] != "any" && w_[0] != "all" &&
      w_[0] != "each" && w_[0] != "true" && w_[0] != "false" && w_[0] != "start" && w_[0] != "end")
    fail(0, "the sentence matches no form (expected e.g. 'If … then …', 'Visit …', 'Do …', 'Always …', "
            "'Group … is …', '… is set on … and reset on …')");
  if (then != std::string::npos) {
    s.link = Sentence::Link::If;
    s.condition = parse_expr(1, then, Ctx{});
    rb = then + 1;
  } else if (iff != std::string::npos) {
    s.link = Sentence::Link::Iff;
    s.condition = parse_expr(iff + iff_len, w_.size(), Ctx{});
    re = iff;
  } else if (unless != std::string::npos) {
    s.link = Sentence::Link::Unless;
    s.condition = parse_expr(unless + 1, w_.size(), Ctx{});
    re = unless;
  }
  s.requirements = parse_requirements(rb, re);
  for (const auto& r : s.requirements) {
    if (r.kind == Requirement::Kind::AddToGroup || r.kind == Requirement::Kind::RemoveFromGroup) {
      const bool add = r.kind == Requirement::Kind::AddToGroup;
      const std::string output = (add ? "_add_to_" : "_remove_from_") + lower(r.group);
      const bool known = std::any_of(m_.group_actions.begin(), m_.group_actions.end(),
                                     [&](const GroupAction& a) { return a.output == output; });
      if (!known) {
        if (const Proposition* p = m_.find_prop(output)) {
          m_.group_actions.push_back({p->name, r.group, add});
        } else {
          m_.propositions.push_back({output, PropKind::Action});
          m_.group_actions.push_back({output, r.group, add});
        }
      }
    }
  }
  m_.sentences.push_back(std::move(s));
}

// Splits a line into tokens: names, parentheses and commas.
std::vector<Token> tokenize(const std::string& line, const SourceLocation& where) {
  std::vector<Token> out;
  for (std::size_t i = 0; i < line.size();) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if (std::isspace(c)) {
      ++i;
    } else if (std::isalnum(c) || c == '_') {
      std::size_t j = i;
      while (j < line.size() && (std::isalnum(static_cast<unsigned char>(line[j])) || line[j] == '_')) ++j;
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
      throw_input_error(loc, std::string("unexpected character '") + line[i] + "' in \"" + trim(line) + "\"");
    }
  }
  return out;
}

}  // namespace

// ------------------------------------------------------------ Mission and groups

const GroupDecl* Mission::find_group(const std::string& group) const {
  const std::string l = lower(group);
  for (const auto& g : groups)
    for (const auto& s : group_spellings(g.name))
      if (s == l) return &g;
  return nullptr;
}

const Proposition* Mission::find_prop(const std::string& prop) const {
  const std::string l = lower(prop);
  for (const auto& p : propositions)
    if (lower(p.name) == l) return &p;
  return nullptr;
}

GroupContents Mission::initial_groups() const {
  GroupContents g;
  for (const auto& d : groups) g.members[d.name] = d.members;
  for (const auto& c : correspondences)
    if (!c.from.empty()) g.correspondences.push_back({c.from, c.to});
  return g;
}

const std::vector<std::string>& GroupContents::of(const std::string& group) const {
  static const std::vector<std::string> none;
  auto it = members.find(group);
  return it == members.end() ? none : it->second;
}

void GroupContents::add_to_group(const std::string& group, const std::string& member) {
  auto& list = members[group];
  if (std::find(list.begin(), list.end(), member) == list.end()) list.push_back(member);
}

bool GroupContents::remove_from_group(const std::string& group, const std::string& member) {
  auto& list = members[group];
  auto it = std::find(list.begin(), list.end(), member);
  if (it == list.end()) return false;
  const auto index = static_cast<std::size_t>(it - list.begin());
  list.erase(it);
  for (const auto& [from, to] : correspondences) {
    if (from != group) continue;
    auto& partners = members[to];
    if (index < partners.size()) partners.erase(partners.begin() + static_cast<std::ptrdiff_t>(index));
  }
  return true;
}

void GroupContents::set_partner(const std::string& group, const std::string& member,
                                const std::string& partner_group, const std::string& partner) {
  add_to_group(group, member);
  const auto& list = members[group];
  const auto index = static_cast<std::size_t>(std::find(list.begin(), list.end(), member) - list.begin());
  auto& partners = members[partner_group];
  if (index < partners.size()) {
    partners[index] = partner;
  } else if (index == partners.size()) {
    partners.push_back(partner);
  } else {
    throw Error(ErrorKind::Usage, "cannot pair '" + member + "' of " + group + " with '" + partner +
                                      "': the earlier members of " + group + " have no partner in " +
                                      partner_group + " yet");
  }
}

std::string default_member_name(const std::string& group, const GroupContents& contents) {
  std::string stem = lower(group);
  if (stem.size() > 1 && stem.back() == 's') stem.pop_back();
  for (std::size_t n = 1;; ++n) {
    const std::string name = stem + std::to_string(n);
    const bool taken = std::any_of(contents.members.begin(), contents.members.end(), [&](const auto& g) {
      return std::any_of(g.second.begin(), g.second.end(), [&](const std::string& m) { return lower(m) == name; });
    });
    if (!taken) return name;
  }
}

GroupContents apply_overrides(const Mission& mission, const GroupOverrides& overrides) {
  GroupContents g = mission.initial_groups();
  auto resolve = [&](const std::string& name) {
    const GroupDecl* d = mission.find_group(name);
    if (!d) {
      std::string known;
      for (const auto& x : mission.groups) known += (known.empty() ? "" : ", ") + x.name;
      throw Error(ErrorKind::Usage, "the mission has no group '" + name + "' (groups: " +
                                        (known.empty() ? "none" : known) + ")");
    }
    return d->name;
  };
  for (const auto& [name, members] : overrides.groups) g.members[resolve(name)] = members;
  for (const auto& [name, pairs] : overrides.correspondences) {
    const std::string group = resolve(name);
    std::vector<std::string> partner_groups;
    for (const auto& [from, to] : g.correspondences) {
      if (from == group) partner_groups.push_back(to);
      if (to == group) partner_groups.push_back(from);
    }
    if (partner_groups.empty())
      throw Error(ErrorKind::Usage, "group " + group + " corresponds to no group");
    for (const auto& [member, partner] : pairs) {
      std::string target = partner_groups.front();
      for (const auto& pg : partner_groups) {
        const auto& list = g.of(pg);
        if (std::find(list.begin(), list.end(), partner) != list.end()) target = pg;
      }
      g.set_partner(group, member, target, partner);
    }
  }
  return g;
}

// ------------------------------------------------------------ parse_mission

Mission parse_mission(const SpecSettings& settings, const RegionMap& regions, const std::string& file) {
  Mission m;
  m.file = file;
  const auto slash = file.find_last_of('/');
  m.name = slash == std::string::npos ? file : file.substr(slash + 1);
  m.regions = regions;
  for (const auto& [name, enabled] : settings.sensors) {
    if (enabled) m.propositions.push_back({name, PropKind::Sensor});
    else m.disabled.push_back(name);
  }
  for (const auto& [name, enabled] : settings.actions) {
    if (enabled) m.propositions.push_back({name, PropKind::Action});
    else m.disabled.push_back(name);
  }
  for (const auto& name : settings.customs) m.propositions.push_back({name, PropKind::Custom});
  for (const auto& r : regions.regions) m.propositions.push_back({r, PropKind::Region});
  {
    std::set<std::string> seen;
    for (const auto& p : m.propositions)
      if (!seen.insert(lower(p.name)).second)
        throw_input_error({file, 0, 0}, "proposition '" + p.name + "' is declared twice (names are "
                                        "case-insensitive; regions count as propositions)");
  }
  auto parser = settings.compile_options.find("parser");
  const std::string parser_name = parser == settings.compile_options.end() ? "structured" : lower(parser->second);
  if (parser_name == "ltl") {
    m.ltl = true;
    std::string text;
    for (const auto& l : settings.spec_lines) text += l + "\n";
    m.sentences = parse_ltl(text, settings.spec_first_line, m);
    return m;
  }
  if (parser_name != "structured" && parser_name != "nltk")
    throw_input_error({file, 0, 0}, "CompileOptions parser: " + parser->second +
                                        " is not supported (use structured, nltk or ltl)");

  struct Line {
    std::string text;
    SourceLocation where;
    std::vector<Token> tokens;
  };
  std::vector<Line> lines;
  for (std::size_t i = 0; i < settings.spec_lines.size(); ++i) {
    std::string raw = settings.spec_lines[i];
    const auto hash = raw.find('#');
    if (hash != std::string::npos) raw = raw.substr(0, hash);
    if (trim(raw).empty()) continue;
    SourceLocation where{file, settings.spec_first_line + static_cast<int>(i),
                         static_cast<int>(raw.find_first_not_of(" \t")) + 1};
    lines.push_back({trim(raw), where, tokenize(raw, where)});
  }
  for (const auto& l : lines) SentenceParser(m, l.text, l.where, l.tokens).parse_declaration_pass();
  for (const auto& l : lines) SentenceParser(m, l.text, l.where, l.tokens).parse();
  return m;
}

Mission mission_from_text(const std::string& spec_text, const std::vector<std::string>& sensors,
                          const std::vector<std::string>& actions,
                          const std::vector<std::string>& customs, const RegionMap& regions,
                          const std::string& file) {
  SpecSettings s;
  for (const auto& x : sensors) s.sensors.push_back({x, true});
  for (const auto& x : actions) s.actions.push_back({x, true});
  s.customs = customs;
  s.spec_first_line = 1;
  std::string line;
  for (char c : spec_text) {
    if (c == '\n') s.spec_lines.push_back(line), line.clear();
    else line += c;
  }
  if (!line.empty()) s.spec_lines.push_back(line);
  return parse_mission(s, regions, file);
}

}  // namespace gr1x
