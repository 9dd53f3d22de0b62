// Rules: requirements, alone (`Visit R`, `Do a`, `Always not R`) or under a
// condition — `If C then R`, `R if and only if C` (or `iff`), `R unless C`.
// Which part of the Spec a requirement lands in follows from what it names:
// only sensors → the environment's; anything of the robot's → the system's.

#include "sentence_forms.hpp"
#include "sentence_parser.hpp"
#include "translator.hpp"

namespace gr1x {

namespace {

// `if and only if` or `iff` after the first word: (index, length).
std::pair<std::size_t, std::size_t> iff_at(const SentenceParser& p) {
  const std::size_t i = p.find(1, p.size(), {"if", "and", "only", "if"});
  if (i != std::string::npos) return {i, 4};
  return {p.find(1, p.size(), {"iff"}), 1};
}

enum class Link { None, If, Unless, Iff };

void parse_rule(SentenceParser& p, const SentenceForm& self, Link link) {
  Sentence s = p.make(self);
  std::size_t rb = 0, re = p.size();
  switch (link) {
    case Link::If: {
      const std::size_t then = p.find(1, p.size(), {"then"});
      if (then == std::string::npos) p.fail(0, "expected 'then' after 'If …'");
      s.condition = p.parse_expr(1, then);
      rb = then + 1;
      break;
    }
    case Link::Iff: {
      const auto [iff, length] = iff_at(p);
      s.condition = p.parse_expr(iff + length, p.size());
      re = iff;
      break;
    }
    case Link::Unless: {
      const std::size_t unless = p.find(0, p.size(), {"unless"});
      s.condition = p.parse_expr(unless + 1, p.size());
      re = unless;
      break;
    }
    case Link::None: break;
  }
  s.requirements = p.parse_requirements(rb, re);
  p.mission().sentences.push_back(std::move(s));
}

void translate_rule(Translator& t, const Sentence& s, const Binding& b, Link link) {
  auto& f = t.formulas();
  const Origin origin{s.where, s.text};
  for (const auto& r : s.requirements) {
    const bool liveness = r.kind == Requirement::Kind::Liveness;
    FormulaId body = f.constant(true);
    bool env = false;
    switch (r.kind) {
      case Requirement::Kind::Safety:
      case Requirement::Kind::Liveness:
        body = t.tr(r.body, b, liveness, s);
        env = t.sensors_only(r.body);
        break;
      case Requirement::Kind::Stay: body = t.stay(); break;
      case Requirement::Kind::StayAtGoal: body = f.implies(t.tr(r.body, b, true, s), t.stay()); break;
      case Requirement::Kind::AddToGroup:
      case Requirement::Kind::RemoveFromGroup: {
        const bool add = r.kind == Requirement::Kind::AddToGroup;
        for (const auto& a : t.mission().group_actions)
          if (a.group == r.group && a.add == add) body = t.atom(a.output, true);
        break;
      }
    }
    FormulaId x = body;
    if (link != Link::None) {
      const FormulaId c = t.tr(s.condition, b, liveness, s);
      switch (link) {
        case Link::If: x = f.implies(c, body); break;
        case Link::Unless: x = f.implies(f.negate(c), body); break;
        case Link::Iff: x = f.iff(c, body); break;
        case Link::None: break;
      }
    }
    if (liveness) {
      t.add(env ? SpecPart::EnvLiveness : SpecPart::SysLiveness, x, origin);
      continue;
    }
    if (env) {
      const Spec& spec = t.spec();
      for (VarId v : support(f, x).next)
        if (!spec.is_input(v))
          t.fail(s, "this environment assumption depends on the robot's next move ('" + spec.var_name(v) +
                        "'); use past tense (you were in …, you activated …) for robot propositions");
    }
    t.add(env ? SpecPart::EnvSafety : SpecPart::SysSafety, x, origin);
  }
}

}  // namespace

bool match_if_then(const SentenceParser& p, const SentenceForm& self) { return starts_with_first_word(p, self); }
void parse_if_then(SentenceParser& p, const SentenceForm& self) { parse_rule(p, self, Link::If); }
void translate_if_then(Translator& t, const Sentence& s, const Binding& b) { translate_rule(t, s, b, Link::If); }

bool match_iff(const SentenceParser& p, const SentenceForm&) { return iff_at(p).first != std::string::npos; }
void parse_iff(SentenceParser& p, const SentenceForm& self) { parse_rule(p, self, Link::Iff); }
void translate_iff(Translator& t, const Sentence& s, const Binding& b) { translate_rule(t, s, b, Link::Iff); }

bool match_unless(const SentenceParser& p, const SentenceForm&) {
  return p.find(0, p.size(), {"unless"}) != std::string::npos;
}
void parse_unless(SentenceParser& p, const SentenceForm& self) { parse_rule(p, self, Link::Unless); }
void translate_unless(Translator& t, const Sentence& s, const Binding& b) { translate_rule(t, s, b, Link::Unless); }

bool match_requirement(const SentenceParser& p, const SentenceForm& self) {
  return starts_with_first_word(p, self) || p.is_subject(0) || p.mission().find_prop(p.token(0)) != nullptr;
}
void parse_requirement_sentence(SentenceParser& p, const SentenceForm& self) { parse_rule(p, self, Link::None); }
void translate_requirement(Translator& t, const Sentence& s, const Binding& b) {
  translate_rule(t, s, b, Link::None);
}

}  // namespace gr1x
