// Initial conditions: `Environment starts with φ | false | true` and
// `Robot starts [in R] [with φ | false | true]`, where R is a formula over
// regions (`in kitchen`, `in (r1 or r2)`, `in any Rooms`).
#include <set>

#include "sentence_forms.hpp"
#include "sentence_parser.hpp"
#include "translator.hpp"

namespace gr1x {

namespace {

bool starts(const SentenceParser& p, std::size_t i) { return p.word(i) == "starts" || p.word(i) == "start"; }

// `with φ`, `with false`, `with true` from word i to the end.
void parse_with(SentenceParser& p, Sentence& s, std::size_t i) {
  if (i + 1 == p.size() && (p.word(i) == "false" || p.word(i) == "true")) {
    s.init_with = p.word(i) == "false" ? Sentence::InitWith::False : Sentence::InitWith::True;
    s.body.kind = Expr::Kind::True;
  } else {
    s.body = p.parse_expr(i, p.size());
  }
}

// `starts in R`: every atom of R must be a place.
void check_places(SentenceParser& p, const Expr& e) {
  auto fail = [&](const std::string& message) { p.fail_at(e.where, message); };
  switch (e.kind) {
    case Expr::Kind::Prop: {
      const Proposition* prop = p.mission().find_prop(e.name);
      if (prop->kind != PropKind::Region) fail("'" + prop->name + "' is " + with_article(prop->kind) + ", not a region");
      return;
    }
    case Expr::Kind::Any:
    case Expr::Kind::All:
    case Expr::Kind::Each:
    case Expr::Kind::Corresponding: {
      const GroupDecl& g = *p.mission().find_group(e.name);
      if (g.usage_known && g.usage != PropKind::Region)
        fail("group '" + g.name + "' holds " + to_string(g.usage) + "s, not regions");
      p.note_usage(g, PropKind::Region);
      return;
    }
    case Expr::Kind::StartOf:
    case Expr::Kind::EndOf:
      fail("'start of' and 'end of' speak of a change; where the robot starts is a place");
      return;
    default:
      for (const auto& a : e.args) check_places(p, a);
  }
}

}  // namespace

bool match_env_init(const SentenceParser& p, const SentenceForm& self) {
  return starts_with_first_word(p, self) && starts(p, 1);
}

void parse_env_init(SentenceParser& p, const SentenceForm& self) {
  Sentence s = p.make(self);
  if (p.word(2) != "with") p.fail(2, "expected 'Environment starts with …'");
  parse_with(p, s, 3);
  p.mission().sentences.push_back(std::move(s));
}

void translate_env_init(Translator& t, const Sentence& s, const Binding& b) {
  auto& f = t.formulas();
  const Spec& spec = t.spec();
  FormulaId x = t.tr(s.body, b, true, s);
  std::vector<FormulaId> all;
  if (s.init_with != Sentence::InitWith::Formula)
    for (VarId v = 0; v < spec.num_inputs(); ++v)
      all.push_back(s.init_with == Sentence::InitWith::True ? f.var(v) : f.negate(f.var(v)));
  if (!all.empty()) x = f.conj(all);
  for (VarId v : support(f, x).current)
    if (!spec.is_input(v))
      t.fail(s, "the environment's initial condition names robot proposition '" + spec.var_name(v) + "'");
  const Origin origin{s.where, s.text};
  for (FormulaId part : all.empty() ? std::vector<FormulaId>{x} : all) t.add(SpecPart::EnvInit, part, origin);
}

bool match_robot_init(const SentenceParser& p, const SentenceForm& self) {
  if (!starts_with_first_word(p, self)) return false;
  return p.word(0) == "the" ? p.word(1) == "robot" && starts(p, 2) : starts(p, 1);
}

void parse_robot_init(SentenceParser& p, const SentenceForm& self) {
  Sentence s = p.make(self);
  std::size_t i = p.word(0) == "the" ? 3 : 2;
  if (p.word(i) == "in") {
    ++i;
    const std::size_t with = p.find(i, p.size(), {"with"});
    const std::size_t end = with == std::string::npos ? p.size() : with;
    if (p.word(i) == "the" && p.word(i + 1) != "corresponding") ++i;  // `in the kitchen`
    SentenceParser::Ctx ctx;
    ctx.region = true;
    s.start = p.parse_expr(i, end, ctx, "'with …' or the end of the sentence after where the robot starts");
    check_places(p, s.start);
    i = end;
    if (i == p.size()) {
      s.body.kind = Expr::Kind::True;
      p.mission().sentences.push_back(std::move(s));
      return;
    }
  }
  if (p.word(i) != "with") p.fail(i, "expected 'Robot starts in R [with …]' or 'Robot starts with …'");
  parse_with(p, s, i + 1);
  p.mission().sentences.push_back(std::move(s));
}

void translate_robot_init(Translator& t, const Sentence& s, const Binding& b) {
  auto& f = t.formulas();
  const Spec& spec = t.spec();
  const Origin origin{s.where, s.text};
  t.add(SpecPart::SysInit, t.tr(s.start, b, true, s), origin);
  t.add(SpecPart::SysInit, t.tr(s.body, b, true, s), origin);
  if (s.init_with == Sentence::InitWith::Formula) return;
  std::set<std::string> named;
  t.collect_names(s.body, named);
  for (VarId v = static_cast<VarId>(spec.num_inputs()); v < spec.num_vars(); ++v) {
    if (t.is_region_variable(v) || named.count(spec.var_name(v))) continue;
    t.add(SpecPart::SysInit, s.init_with == Sentence::InitWith::True ? f.var(v) : f.negate(f.var(v)), origin);
  }
}

}  // namespace gr1x
