// Sentences with memory: `p is set on S and reset on R`, `p is toggled on
// T`, and the two that bring their own memory proposition, `After each time
// C, visit R` and `Visit R at least once`.
#include "sentence_forms.hpp"
#include "sentence_parser.hpp"
#include "translator.hpp"

namespace gr1x {

namespace {

// `p` or `each G` before `is set on` / `is toggled on` (at word `verb`).
Expr settable(SentenceParser& p, std::size_t verb, const char* form) {
  Expr e;
  if (verb == 2 && p.word(0) == "each") {  // `each G is set on …`: one memory per member
    e.kind = Expr::Kind::Each;
    e.where = p.loc(1);
    e.name = p.group_at(1).name;
    return e;
  }
  if (verb != 1) p.fail(0, std::string("expected '") + form + "' with a single proposition p");
  e.kind = Expr::Kind::Prop;
  e.where = p.loc(0);
  e.name = p.prop_at(0).name;
  return e;
}

// The proposition that copy b sets, resets or toggles: a robot proposition
// (checked here, where every kind is known, for `each G` too).
const std::string& settable_name(Translator& t, const Sentence& s, const Binding& b, const char* verb) {
  const Expr& e = s.body;
  const std::string& name = e.kind == Expr::Kind::Prop ? e.name : t.group(e.name).members[b.at(e.name)];
  const PropKind kind = t.kind_of(name);
  if (kind == PropKind::Sensor || kind == PropKind::Region) {
    const std::string what = e.kind == Expr::Kind::Prop
                                 ? "'" + name + "' is " + with_article(kind)
                                 : "group '" + e.name + "' holds " + to_string(kind) + "s";
    throw_input_error(e.where, what + "; only the robot's actions and custom propositions can be " + verb +
                                   " in \"" + s.text + "\"");
  }
  return name;
}

}  // namespace

bool match_set_reset(const SentenceParser& p, const SentenceForm&) {
  return p.find(0, p.size(), {"is", "set", "on"}) != std::string::npos;
}

void parse_set_reset(SentenceParser& p, const SentenceForm& self) {
  Sentence s = p.make(self);
  const std::size_t i = p.find(0, p.size(), {"is", "set", "on"});
  s.body = settable(p, i, "p is set on S and reset on R");
  const std::size_t r = p.find(i + 3, p.size(), {"and", "reset", "on"});
  if (r == std::string::npos) p.fail(i, "expected 'and reset on …'");
  s.condition = p.parse_expr(i + 3, r);
  s.reset = p.parse_expr(r + 3, p.size());
  p.mission().sentences.push_back(std::move(s));
}

void translate_set_reset(Translator& t, const Sentence& s, const Binding& b) {
  auto& f = t.formulas();
  const std::string& name = settable_name(t, s, b, "set and reset");
  const FormulaId now = t.atom(name, false), next = t.atom(name, true);
  const FormulaId set = t.tr(s.condition, b, false, s), reset = t.tr(s.reset, b, false, s);
  const Origin origin{s.where, s.text};
  t.add(SpecPart::SysSafety, f.implies(f.conj(set, f.negate(reset)), next), origin);
  t.add(SpecPart::SysSafety, f.implies(f.conj(now, f.negate(reset)), next), origin);
  t.add(SpecPart::SysSafety, f.implies(reset, f.negate(next)), origin);
  t.add(SpecPart::SysSafety, f.implies(f.conj(f.negate(now), f.negate(set)), f.negate(next)), origin);
}

bool match_toggle(const SentenceParser& p, const SentenceForm&) {
  return p.find(0, p.size(), {"is", "toggled", "on"}) != std::string::npos;
}

void parse_toggle(SentenceParser& p, const SentenceForm& self) {
  Sentence s = p.make(self);
  const std::size_t i = p.find(0, p.size(), {"is", "toggled", "on"});
  if (i != 1) p.fail(0, "expected 'p is toggled on T' with a single proposition p");
  s.body = settable(p, i, "p is toggled on T");
  s.condition = p.parse_expr(i + 3, p.size());
  p.mission().sentences.push_back(std::move(s));
}

void translate_toggle(Translator& t, const Sentence& s, const Binding& b) {
  auto& f = t.formulas();
  const std::string& name = settable_name(t, s, b, "toggled");
  const FormulaId now = t.atom(name, false), next = t.atom(name, true);
  const FormulaId flip = t.tr(s.condition, b, false, s);
  const Origin origin{s.where, s.text};
  t.add(SpecPart::SysSafety, f.implies(flip, f.iff(next, f.negate(now))), origin);
  t.add(SpecPart::SysSafety, f.implies(f.negate(flip), f.iff(next, now)), origin);
}

bool match_after_each(const SentenceParser& p, const SentenceForm& self) {
  return starts_with_first_word(p, self) && p.at(1, {"each", "time"});
}

void parse_after_each(SentenceParser& p, const SentenceForm& self) {
  Sentence s = p.make(self);
  std::size_t v = p.find(3, p.size(), {","});
  std::size_t goal = v + 1;
  if (v == std::string::npos) {
    v = p.find(3, p.size(), {"visit"});
    if (v == std::string::npos) v = p.find(3, p.size(), {"go", "to"});
    goal = v;
  }
  if (v == std::string::npos) p.fail(0, "expected 'After each time C, visit R'");
  s.condition = p.parse_expr(3, v);
  auto reqs = p.parse_requirements(goal, p.size());
  if (reqs.size() != 1 || reqs[0].kind != Requirement::Kind::Liveness)
    p.fail(goal, "expected 'visit R' or 'go to R' after 'After each time C,'");
  s.body = reqs[0].body;
  Mission& m = p.mission();
  s.prop = "_after_each_" + std::to_string(m.memory_props.size() + 1);
  m.memory_props.push_back(s.prop);
  m.sentences.push_back(std::move(s));
}

void translate_after_each(Translator& t, const Sentence& s, const Binding& b) {
  // The memory remembers C until the robot reaches the goal.
  auto& f = t.formulas();
  const std::string name = t.memory_name(s, b);
  const FormulaId mem = t.atom(name, false), next = t.atom(name, true);
  const FormulaId c = t.tr(s.condition, b, false, s), goal = t.tr(s.body, b, false, s);
  const Origin origin{s.where, s.text};
  t.add(SpecPart::SysInit, f.negate(mem), origin);
  t.add(SpecPart::SysSafety, f.iff(next, f.conj(f.disj(c, mem), f.negate(goal))), origin);
  t.add(SpecPart::SysLiveness, f.negate(mem), origin);
}

bool match_at_least_once(const SentenceParser& p, const SentenceForm&) {
  return p.size() > 3 && p.at(p.size() - 3, {"at", "least", "once"});
}

void parse_at_least_once(SentenceParser& p, const SentenceForm& self) {
  Sentence s = p.make(self);
  auto reqs = p.parse_requirements(0, p.size() - 3);
  if (reqs.size() != 1 || reqs[0].kind != Requirement::Kind::Liveness) p.fail(0, "expected 'Visit R at least once'");
  s.body = reqs[0].body;
  Mission& m = p.mission();
  s.prop = "_at_least_once_" + std::to_string(m.memory_props.size() + 1);
  m.memory_props.push_back(s.prop);
  m.sentences.push_back(std::move(s));
}

void translate_at_least_once(Translator& t, const Sentence& s, const Binding& b) {
  auto& f = t.formulas();
  const std::string name = t.memory_name(s, b);
  const FormulaId mem = t.atom(name, false), next = t.atom(name, true);
  const Origin origin{s.where, s.text};
  t.add(SpecPart::SysInit, f.negate(mem), origin);
  t.add(SpecPart::SysSafety, f.iff(next, f.disj(mem, t.tr(s.body, b, false, s))), origin);
  t.add(SpecPart::SysLiveness, mem, origin);
}

void declare_memory(Translator& t, const Sentence& s, const Binding& b) { t.declare_output(t.memory_name(s, b)); }

}  // namespace gr1x
