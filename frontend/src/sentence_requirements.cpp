// Requirements: what a sentence asks of the robot (`visit R`, `do a`,
// `always not R`, `stay there`, `add to group G`, `resynthesize`, …), the
// part after `then` or before `if and only if` / `unless`.
#include <algorithm>
#include <set>

#include "sentence_parser.hpp"
#include "text.hpp"

namespace gr1x {

namespace {

// The words a requirement may start with: `… and <one of these>` starts the
// next requirement of a conjunction (`visit r1 and do a`).
const std::set<std::string> kRequirementVerbs = {"visit", "go",   "do",         "stay",        "add",
                                                 "remove", "always", "infinitely", "resynthesize"};

}  // namespace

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
  r.where = loc(b);
  if (e - b == 2 && at(b, {"stay", "there"})) {
    if (previous && previous->kind == Requirement::Kind::Liveness) {
      r.kind = Requirement::Kind::StayAtGoal;
      r.body = previous->body;
    } else {
      r.kind = Requirement::Kind::Stay;
    }
    return r;
  }
  // `[do] add to [group] G`, `[do] remove from [group] G`: the group's
  // open-world action.
  const std::size_t verb = at(b, {"do"}) && (at(b + 1, {"add", "to"}) || at(b + 1, {"remove", "from"})) ? b + 1 : b;
  if (at(verb, {"add", "to"}) || at(verb, {"remove", "from"})) {
    const bool add = word(verb) == "add";
    r.kind = add ? Requirement::Kind::AddToGroup : Requirement::Kind::RemoveFromGroup;
    const std::string phrase = add ? "add to" : "remove from";
    std::size_t name = verb + 2;
    // `add to group G`; but `add to Group` names a group called Group.
    if (word(name) == "group" && !(e == name + 1 && mission().find_group(token(name)))) ++name;
    if (name >= e) fail(name, "expected a group name after '" + phrase + (name > verb + 2 ? " group" : "") + "'");
    if (e != name + 1)
      fail(name + 1, "expected the end of the requirement after '" + phrase + " " + token(name) +
                         "' (one group per action: '" + phrase + " group NAME')");
    r.group = group_at(name).name;
    record_group_action(r);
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

// One action per group and direction, `_add_to_<group>` (lower case), as
// LTLMoP names it; a declared proposition of that name is used as it is.
void SentenceParser::record_group_action(const Requirement& r) {
  const bool add = r.kind == Requirement::Kind::AddToGroup;
  const std::string output = (add ? "_add_to_" : "_remove_from_") + text::lower(r.group);
  const bool known = std::any_of(m_.group_actions.begin(), m_.group_actions.end(),
                                 [&](const GroupAction& a) { return a.output == output; });
  if (known) return;
  if (const Proposition* p = m_.find_prop(output)) {
    if (p->kind == PropKind::Sensor || p->kind == PropKind::Region)
      throw_input_error(r.where, "'" + p->name + "' is " + with_article(p->kind) + ", but '" +
                                     (add ? "add to " : "remove from ") + r.group +
                                     "' needs it to be a robot action");
    m_.group_actions.push_back({p->name, r.group, add});
  } else {
    m_.propositions.push_back({output, PropKind::Action, r.where});
    m_.group_actions.push_back({output, r.group, add});
  }
}

}  // namespace gr1x
