// gr1x — the initial-condition semantics of a GR(1) game.
//
// Part of the IR: front ends name a format's default semantics, engines and
// strategies take it, and the CLI prints it. It lives here, not with the
// engines, so that the front end depends on the IR alone.
#pragma once

#include <optional>
#include <string_view>

namespace gr1x {

enum class Semantics {
  Standard,  // ∀x θe(x) → ∃y θs(x,y) ∧ (x,y) ∈ W   (slugs default, gr1c ALL_ENV_EXIST_SYS_INIT)
  Robotics,  // ∀x,y θe(x) ∧ θs(x,y) → (x,y) ∈ W   (slugs --sysInitRoboticsSemantics, LTLMoP)
};

// "standard" or "robotics".
const char* to_string(Semantics s);
// The inverse of to_string; nullopt for any other text.
std::optional<Semantics> semantics_from_name(std::string_view name);

}  // namespace gr1x
