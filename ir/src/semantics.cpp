#include "gr1x/semantics.hpp"

namespace gr1x {

const char* to_string(Semantics s) { return s == Semantics::Standard ? "standard" : "robotics"; }

std::optional<Semantics> semantics_from_name(std::string_view name) {
  if (name == "standard") return Semantics::Standard;
  if (name == "robotics") return Semantics::Robotics;
  return std::nullopt;
}

}  // namespace gr1x
