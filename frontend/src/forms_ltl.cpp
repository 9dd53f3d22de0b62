// Pure LTL (`parser: ltl`, parsed by ltl_parser.cpp): where each conjunct
// goes, and LTLMoP's FOLLOW_SENSOR_CONSTRAINTS macro.
#include <algorithm>

#include "sentence_forms.hpp"
#include "translator.hpp"

namespace gr1x {

void translate_ltl(Translator& t, const Sentence& s, const Binding& b) {
  auto& f = t.formulas();
  const Spec& spec = t.spec();
  const bool liveness = s.ltl_part == Sentence::LtlPart::Liveness;
  const FormulaId x = t.tr(s.body, b, liveness, s);
  const Support sup = support(f, x);
  auto all_inputs = [&](const std::vector<VarId>& vs) {
    return std::all_of(vs.begin(), vs.end(), [&](VarId v) { return spec.is_input(v); });
  };
  auto first_output = [&](const std::vector<VarId>& vs) {
    return spec.var_name(*std::find_if(vs.begin(), vs.end(), [&](VarId v) { return !spec.is_input(v); }));
  };
  const Origin origin{s.where, s.text};
  const bool assumption = s.ltl_side == Sentence::LtlSide::Assumption;
  const bool guarantee = s.ltl_side == Sentence::LtlSide::Guarantee;
  switch (s.ltl_part) {
    case Sentence::LtlPart::Init:
      if (!sup.next.empty()) t.fail(s, "an initial condition cannot use next()");
      if (assumption && !all_inputs(sup.current))
        t.fail(s, "the environment's initial condition (above the '--' line) names robot proposition '" +
                      first_output(sup.current) + "'");
      if (!guarantee && (assumption || (all_inputs(sup.current) && !sup.current.empty())))
        t.add(SpecPart::EnvInit, x, origin);
      else
        t.add(SpecPart::SysInit, x, origin);
      return;
    case Sentence::LtlPart::Safety: {
      if (assumption && !all_inputs(sup.next))
        t.fail(s, "an assumption (above the '--' line) cannot constrain the robot's next move ('" +
                      first_output(sup.next) + "')");
      // Without the separator, an assumption constrains the next sensor
      // values (or only sensors).
      const bool env = !guarantee && (assumption || (all_inputs(sup.next) &&
                                                     (!sup.next.empty() || (!sup.current.empty() &&
                                                                            all_inputs(sup.current)))));
      t.add(env ? SpecPart::EnvSafety : SpecPart::SysSafety, x, origin);
      return;
    }
    case Sentence::LtlPart::Liveness: {
      const bool env = !guarantee && (assumption || (all_inputs(sup.current) && !sup.current.empty()));
      t.add(env ? SpecPart::EnvLiveness : SpecPart::SysLiveness, x, origin);
      return;
    }
  }
}

// The followed target is somewhere on the map at the start and moves, like
// the robot, only to adjacent regions (or stays): LTLMoP's mirror of the
// map's topology over the sensors sbit0… that encode the target's region.
void translate_follow_target(Translator& t, const Sentence& s, const Binding&) {
  if (s.ltl_side == Sentence::LtlSide::Guarantee)
    t.fail(s, "FOLLOW_SENSOR_CONSTRAINTS constrains the environment: write it above the '--' line");
  auto& f = t.formulas();
  const RegionMap& map = t.mission().regions;
  const std::vector<VarId> bits = t.target_bits(s);
  const Origin origin{s.where, s.text};
  std::vector<FormulaId> somewhere;
  for (std::size_t k = 0; k < map.regions.size(); ++k) somewhere.push_back(t.region_code(bits, k, false));
  t.add(SpecPart::EnvInit, f.disj(somewhere), origin);
  for (std::size_t k = 0; k < map.regions.size(); ++k) {
    std::vector<FormulaId> to;
    for (std::size_t j = 0; j < map.regions.size(); ++j)
      if (map.are_adjacent(k, j)) to.push_back(t.region_code(bits, j, true));
    t.add(SpecPart::EnvSafety, f.implies(t.region_code(bits, k, false), f.disj(to)), origin);
  }
}

}  // namespace gr1x
