// Mission + group contents → GR(1) Spec.
#include <algorithm>
#include <cctype>
#include <deque>
#include <functional>
#include <optional>
#include <set>

#include "gr1x/structured_english.hpp"

namespace gr1x {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

enum class Part { EnvInit, SysInit, EnvSafety, SysSafety, EnvLiveness, SysLiveness };

// Which group members a copy of an `each` / `the corresponding` sentence
// stands for: group name → member index.
using Binding = std::map<std::string, std::size_t>;

class Translator {
 public:
  Translator(const Mission& m, const GroupContents& g, const TranslateOptions& o)
      : m_(m), contents_(g), options_(o) {}

  Spec run();

 private:
  struct Group {
    std::vector<std::string> members;  // declared spellings
    PropKind kind;
  };

  void resolve_groups();
  void declare_variables();
  void add_region_constraints();
  std::vector<std::string> iteration_groups(const Sentence& s) const;
  void for_each_copy(const Sentence& s, const std::function<void(const Binding&)>& visit) const;
  std::string memory_name(const Sentence& s, const Binding& b) const;
  void translate_sentence(const Sentence& s);
  void translate_copy(const Sentence& s, const Binding& b);

  FormulaId atom(const std::string& name, bool primed);
  FormulaId region(std::size_t k, bool primed);
  FormulaId exactly_one_region(bool primed);
  FormulaId stay();
  FormulaId tr(const Expr& e, const Binding& b, bool drop_next, const Sentence& s);
  const std::string& partner(const std::string& target, const Binding& b, const Sentence& s);
  bool sensors_only(const Expr& e) const;
  void collect_names(const Expr& e, std::set<std::string>& out) const;
  void add(Part part, FormulaId f, const Origin& origin);
  [[noreturn]] void fail(const Sentence& s, const std::string& message) const {
    throw_input_error(s.where, message + " in \"" + s.text + "\"");
  }

  const Mission& m_;
  const GroupContents& contents_;
  TranslateOptions options_;
  Spec spec_;
  std::map<std::string, Group> groups_;
  std::map<std::string, PropKind> kind_;   // every proposition, declared spelling
  std::map<std::string, std::string> canonical_;  // lower-case → declared spelling
  std::vector<std::string> new_sensors_, new_actions_;
  std::map<std::string, VarId> var_;
  std::map<std::string, std::size_t> region_index_;
  std::size_t region_bits_ = 0;
  VarId first_region_var_ = 0;
  std::set<std::pair<int, FormulaId>> seen_;
};

FormulaId Translator::region(std::size_t k, bool primed) {
  auto& f = spec_.formulas;
  if (options_.region_encoding == RegionEncoding::OneHot)
    return f.var(first_region_var_ + static_cast<VarId>(k), primed);
  std::vector<FormulaId> bits;
  for (std::size_t i = 0; i < region_bits_; ++i) {
    const bool one = (k >> (region_bits_ - 1 - i)) & 1u;
    const FormulaId v = f.var(first_region_var_ + static_cast<VarId>(i), primed);
    bits.push_back(one ? v : f.negate(v));
  }
  return f.conj(bits);
}

FormulaId Translator::atom(const std::string& name, bool primed) {
  if (auto it = region_index_.find(name); it != region_index_.end()) return region(it->second, primed);
  return spec_.formulas.var(var_.at(name), primed);
}

FormulaId Translator::exactly_one_region(bool primed) {
  auto& f = spec_.formulas;
  const std::size_t n = m_.regions.regions.size();
  std::vector<FormulaId> some, parts;
  for (std::size_t k = 0; k < n; ++k) some.push_back(region(k, primed));
  parts.push_back(f.disj(some));
  if (options_.region_encoding == RegionEncoding::OneHot)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) parts.push_back(f.negate(f.conj(some[i], some[j])));
  return f.conj(parts);
}

FormulaId Translator::stay() {
  auto& f = spec_.formulas;
  const std::size_t n = options_.region_encoding == RegionEncoding::OneHot ? m_.regions.regions.size()
                                                                           : region_bits_;
  std::vector<FormulaId> same;
  for (std::size_t i = 0; i < n; ++i) {
    const VarId v = first_region_var_ + static_cast<VarId>(i);
    same.push_back(f.iff(f.var(v, true), f.var(v, false)));
  }
  return f.conj(same);
}

void Translator::add(Part part, FormulaId f, const Origin& origin) {
  if (spec_.formulas.is_true(f)) return;
  if (!seen_.insert({static_cast<int>(part), f}).second) return;
  std::vector<FormulaId>* list = nullptr;
  std::vector<Origin>* origins = nullptr;
  switch (part) {
    case Part::EnvInit: list = &spec_.env_init, origins = &spec_.env_init_origin; break;
    case Part::SysInit: list = &spec_.sys_init, origins = &spec_.sys_init_origin; break;
    case Part::EnvSafety: list = &spec_.env_safety, origins = &spec_.env_safety_origin; break;
    case Part::SysSafety: list = &spec_.sys_safety, origins = &spec_.sys_safety_origin; break;
    case Part::EnvLiveness: list = &spec_.env_liveness, origins = &spec_.env_liveness_origin; break;
    case Part::SysLiveness: list = &spec_.sys_liveness, origins = &spec_.sys_liveness_origin; break;
  }
  list->push_back(f);
  origins->push_back(origin);
}

void Translator::resolve_groups() {
  for (const auto& p : m_.propositions) {
    kind_[p.name] = p.kind;
    canonical_[lower(p.name)] = p.name;
  }
  for (const auto& d : m_.groups) {
    Group g;
    std::vector<std::string> unknown;
    std::optional<PropKind> kind;
    std::string first;
    for (const auto& raw : contents_.of(d.name)) {
      auto it = canonical_.find(lower(raw));
      if (it == canonical_.end()) {
        unknown.push_back(raw);
        g.members.push_back(raw);
        continue;
      }
      const std::string& name = it->second;
      g.members.push_back(name);
      PropKind k = kind_.at(name);
      if (k == PropKind::Custom) k = PropKind::Action;
      if (kind && *kind != k)
        throw_input_error(d.where, "group '" + d.name + "' mixes kinds: '" + first + "' is " +
                                       with_article(*kind) + ", '" + name + "' is " +
                                       with_article(kind_.at(name)) + " in \"" + d.text + "\"");
      if (!kind) kind = k, first = name;
    }
    g.kind = kind ? *kind : (d.usage_known ? d.usage : PropKind::Action);
    for (const auto& name : unknown) {
      // New members: sensors in sensor groups, otherwise actions.
      if (g.kind == PropKind::Region)
        throw_input_error(d.where, "'" + name + "' is not a region of the map, but group '" + d.name +
                                       "' holds regions");
      const PropKind k = g.kind == PropKind::Sensor ? PropKind::Sensor : PropKind::Action;
      canonical_[lower(name)] = name;
      kind_[name] = k;
      (k == PropKind::Sensor ? new_sensors_ : new_actions_).push_back(name);
    }
    groups_[d.name] = std::move(g);
  }
  for (const auto& c : m_.correspondences) {
    if (c.from.empty()) continue;
    const auto a = groups_.at(c.from).members.size(), b = groups_.at(c.to).members.size();
    if (a != b)
    {
      auto members = [](std::size_t k) { return std::to_string(k) + (k == 1 ? " member" : " members"); };
      throw_input_error(c.where, "groups " + c.from + " (" + members(a) + ") and " + c.to + " (" + members(b) +
                                     ") correspond but have different sizes in \"" + c.text + "\"");
    }
  }
}

void Translator::declare_variables() {
  for (const auto& p : m_.propositions)
    if (p.kind == PropKind::Sensor) var_[p.name] = spec_.add_input(p.name);
  for (const auto& n : new_sensors_) var_[n] = spec_.add_input(n);
  const auto& regions = m_.regions.regions;
  first_region_var_ = static_cast<VarId>(spec_.num_vars());
  for (std::size_t k = 0; k < regions.size(); ++k) region_index_[regions[k]] = k;
  if (options_.region_encoding == RegionEncoding::OneHot) {
    for (const auto& r : regions) spec_.add_output(r);
  } else if (!regions.empty()) {
    region_bits_ = 1;
    while ((std::size_t{1} << region_bits_) < regions.size()) ++region_bits_;
    for (std::size_t i = 0; i < region_bits_; ++i) spec_.add_output("bit" + std::to_string(i));
  }
  for (const auto& p : m_.propositions)
    if (p.kind == PropKind::Action || p.kind == PropKind::Custom) var_[p.name] = spec_.add_output(p.name);
  for (const auto& n : new_actions_) var_[n] = spec_.add_output(n);
  for (const auto& s : m_.sentences) {
    if (s.kind != Sentence::Kind::AfterEach && s.kind != Sentence::Kind::AtLeastOnce) continue;
    for_each_copy(s, [&](const Binding& b) {
      const std::string name = memory_name(s, b);
      if (!var_.count(name)) var_[name] = spec_.add_output(name), kind_[name] = PropKind::Custom;
    });
  }
}

void Translator::add_region_constraints() {
  const auto& map = m_.regions;
  if (map.regions.empty()) return;
  auto& f = spec_.formulas;
  auto origin = [&](std::string text) {
    Origin o;
    o.where.file = map.file;
    o.text = std::move(text);
    return o;
  };
  const Origin one = origin("region map: the robot is in exactly one region");
  add(Part::SysInit, exactly_one_region(false), one);
  add(Part::SysSafety, exactly_one_region(true), one);
  for (std::size_t k = 0; k < map.regions.size(); ++k) {
    std::vector<FormulaId> to;
    for (std::size_t j = 0; j < map.regions.size(); ++j)
      if (map.are_adjacent(k, j)) to.push_back(region(j, true));
    add(Part::SysSafety, f.implies(region(k, false), f.disj(to)),
        origin("region map: from " + map.regions[k] + " the robot moves only to adjacent regions"));
  }
}

const std::string& Translator::partner(const std::string& target, const Binding& b, const Sentence& s) {
  // Breadth-first through the correspondences: chains (G1 ~ G2 ~ G3) pair
  // members by position all along.
  for (const auto& [bound, index] : b) {
    std::set<std::string> visited = {bound};
    std::deque<std::string> queue = {bound};
    while (!queue.empty()) {
      const std::string g = queue.front();
      queue.pop_front();
      if (g == target) {
        const auto& members = groups_.at(target).members;
        if (index >= members.size())
          fail(s, "'" + groups_.at(bound).members[index] + "' of " + bound + " has no partner in " + target);
        return members[index];
      }
      for (const auto& c : m_.correspondences) {
        if (c.from.empty()) continue;
        for (const std::string& next : {c.from == g ? c.to : std::string(), c.to == g ? c.from : std::string()})
          if (!next.empty() && visited.insert(next).second) queue.push_back(next);
      }
    }
    // Proposition pairs (`a, b correspond to x, y`) with a partner in target.
    const std::string& member = groups_.at(bound).members[index];
    for (const auto& c : m_.correspondences)
      for (const auto& [x, y] : c.pairs) {
        const auto& t = groups_.at(target).members;
        if (x == member && std::find(t.begin(), t.end(), y) != t.end()) return y;
        if (y == member && std::find(t.begin(), t.end(), x) != t.end()) return x;
      }
  }
  fail(s, "'the corresponding " + target + "' needs 'any G' or 'each G' in the same sentence, for a group G "
          "corresponding to " + target);
}

FormulaId Translator::tr(const Expr& e, const Binding& b, bool drop_next, const Sentence& s) {
  auto& f = spec_.formulas;
  const bool primed = e.next && !drop_next;
  auto members = [&](const std::string& g) {
    std::vector<FormulaId> out;
    if (auto it = b.find(g); it != b.end()) {
      out.push_back(atom(groups_.at(g).members[it->second], primed));
    } else {
      for (const auto& name : groups_.at(g).members) out.push_back(atom(name, primed));
    }
    return out;
  };
  std::vector<FormulaId> kids;
  for (const auto& a : e.args) kids.push_back(tr(a, b, drop_next, s));
  switch (e.kind) {
    case Expr::Kind::True: return f.constant(true);
    case Expr::Kind::False: return f.constant(false);
    case Expr::Kind::Prop: return atom(e.name, primed);
    case Expr::Kind::Not: return f.negate(kids[0]);
    case Expr::Kind::And: return f.conj(kids);
    case Expr::Kind::Or: return f.disj(kids);
    case Expr::Kind::Implies: return f.implies(kids[0], kids[1]);
    case Expr::Kind::Iff: return f.iff(kids[0], kids[1]);
    case Expr::Kind::Any: return f.disj(members(e.name));
    case Expr::Kind::All: return f.conj(members(e.name));
    case Expr::Kind::Each: {
      auto m = members(e.name);
      return m.size() == 1 ? m[0] : f.conj(m);
    }
    case Expr::Kind::Corresponding: return atom(partner(e.name, b, s), primed);
    case Expr::Kind::StartOf:
    case Expr::Kind::EndOf: {
      const FormulaId now = atom(e.args[0].name, false), next = atom(e.args[0].name, !drop_next);
      return e.kind == Expr::Kind::StartOf ? f.conj(f.negate(now), next) : f.conj(now, f.negate(next));
    }
  }
  return f.constant(true);
}

bool Translator::sensors_only(const Expr& e) const {
  bool any_atom = false, only = true;
  std::function<void(const Expr&)> rec = [&](const Expr& x) {
    switch (x.kind) {
      case Expr::Kind::Prop: any_atom = true, only &= kind_.at(x.name) == PropKind::Sensor; break;
      case Expr::Kind::Any:
      case Expr::Kind::All:
      case Expr::Kind::Each:
      case Expr::Kind::Corresponding: any_atom = true, only &= groups_.at(x.name).kind == PropKind::Sensor; break;
      default: break;
    }
    for (const auto& a : x.args) rec(a);
  };
  rec(e);
  return any_atom && only;
}

void Translator::collect_names(const Expr& e, std::set<std::string>& out) const {
  if (e.kind == Expr::Kind::Prop) out.insert(e.name);
  if (e.kind == Expr::Kind::Any || e.kind == Expr::Kind::All || e.kind == Expr::Kind::Each)
    for (const auto& n : groups_.at(e.name).members) out.insert(n);
  for (const auto& a : e.args) collect_names(a, out);
}

std::vector<std::string> Translator::iteration_groups(const Sentence& s) const {
  // Which groups the sentence is repeated over: every `each G`, and `any G`
  // when the sentence speaks of `the corresponding H`.
  std::set<std::string> each, any;
  bool corresponding = false;
  std::function<void(const Expr&)> scan = [&](const Expr& e) {
    if (e.kind == Expr::Kind::Each) each.insert(e.name);
    if (e.kind == Expr::Kind::Any) any.insert(e.name);
    if (e.kind == Expr::Kind::Corresponding) corresponding = true;
    for (const auto& a : e.args) scan(a);
  };
  scan(s.condition);
  scan(s.body);
  scan(s.reset);
  for (const auto& r : s.requirements) scan(r.body);
  std::vector<std::string> over(each.begin(), each.end());
  if (corresponding) {
    if (each.empty() && any.empty())
      fail(s, "'the corresponding …' needs 'any G' or 'each G' in the same sentence");
    for (const auto& g : any)
      if (!each.count(g)) over.push_back(g);
  }
  return over;
}

void Translator::for_each_copy(const Sentence& s, const std::function<void(const Binding&)>& visit) const {
  const std::vector<std::string> over = iteration_groups(s);
  Binding b;
  std::function<void(std::size_t)> expand = [&](std::size_t i) {
    if (i == over.size()) return visit(b);
    const auto n = groups_.at(over[i]).members.size();
    for (std::size_t k = 0; k < n; ++k) {
      b[over[i]] = k;
      expand(i + 1);
    }
    b.erase(over[i]);
  };
  expand(0);
}

std::string Translator::memory_name(const Sentence& s, const Binding& b) const {
  std::string name = s.prop;
  for (const auto& [group, index] : b) name += "_" + groups_.at(group).members[index];
  return name;
}

void Translator::translate_sentence(const Sentence& s) {
  for_each_copy(s, [&](const Binding& b) { translate_copy(s, b); });
}

void Translator::translate_copy(const Sentence& s, const Binding& b) {
  auto& f = spec_.formulas;
  const Origin origin{s.where, s.text};
  auto p = [&](const std::string& name, bool primed) { return atom(name, primed); };
  auto check_env_safety = [&](FormulaId x) {
    for (VarId v : support(f, x).next)
      if (!spec_.is_input(v))
        fail(s, "this environment assumption depends on the robot's next move ('" + spec_.var_name(v) +
                    "'); use past tense (you were in …, you activated …) for robot propositions");
  };
  switch (s.kind) {
    case Sentence::Kind::EnvInit: {
      FormulaId x = tr(s.body, b, true, s);
      std::vector<FormulaId> all;
      if (s.init_with != Sentence::InitWith::Formula)
        for (VarId v = 0; v < spec_.num_inputs(); ++v)
          all.push_back(s.init_with == Sentence::InitWith::True ? f.var(v) : f.negate(f.var(v)));
      if (!all.empty()) x = f.conj(all);
      for (VarId v : support(f, x).current)
        if (!spec_.is_input(v)) fail(s, "the environment's initial condition names robot proposition '" +
                                            spec_.var_name(v) + "'");
      for (FormulaId part : all.empty() ? std::vector<FormulaId>{x} : all) add(Part::EnvInit, part, origin);
      return;
    }
    case Sentence::Kind::SysInit: {
      if (!s.region.empty()) add(Part::SysInit, p(s.region, false), origin);
      add(Part::SysInit, tr(s.body, b, true, s), origin);
      if (s.init_with != Sentence::InitWith::Formula) {
        std::set<std::string> named;
        collect_names(s.body, named);
        for (VarId v = static_cast<VarId>(spec_.num_inputs()); v < spec_.num_vars(); ++v) {
          const std::string& name = spec_.var_name(v);
          if (region_index_.count(name) || named.count(name)) continue;
          if (options_.region_encoding == RegionEncoding::Bits && v < first_region_var_ + region_bits_) continue;
          add(Part::SysInit, s.init_with == Sentence::InitWith::True ? f.var(v) : f.negate(f.var(v)), origin);
        }
      }
      return;
    }
    case Sentence::Kind::SetReset:
    case Sentence::Kind::Toggle: {
      std::string name = s.prop;
      if (name.empty()) {  // `each G is set on …`
        const Group& g = groups_.at(s.body.name);
        if (g.kind == PropKind::Sensor || g.kind == PropKind::Region)
          fail(s, "group '" + s.body.name + "' holds " + to_string(g.kind) +
                      "s; only the robot's actions and custom propositions can be set and reset");
        name = g.members[b.at(s.body.name)];
      }
      const FormulaId now = p(name, false), next = p(name, true);
      const FormulaId set = tr(s.condition, b, false, s);
      if (s.kind == Sentence::Kind::Toggle) {
        add(Part::SysSafety, f.implies(set, f.iff(next, f.negate(now))), origin);
        add(Part::SysSafety, f.implies(f.negate(set), f.iff(next, now)), origin);
        return;
      }
      const FormulaId reset = tr(s.reset, b, false, s);
      add(Part::SysSafety, f.implies(f.conj(set, f.negate(reset)), next), origin);
      add(Part::SysSafety, f.implies(f.conj(now, f.negate(reset)), next), origin);
      add(Part::SysSafety, f.implies(reset, f.negate(next)), origin);
      add(Part::SysSafety, f.implies(f.conj(f.negate(now), f.negate(set)), f.negate(next)), origin);
      return;
    }
    case Sentence::Kind::AfterEach: {
      // The memory remembers C until the robot reaches the goal.
      const FormulaId mem = p(memory_name(s, b), false), next = p(memory_name(s, b), true);
      const FormulaId c = tr(s.condition, b, false, s), goal = tr(s.body, b, false, s);
      add(Part::SysInit, f.negate(mem), origin);
      add(Part::SysSafety, f.iff(next, f.conj(f.disj(c, mem), f.negate(goal))), origin);
      add(Part::SysLiveness, f.negate(mem), origin);
      return;
    }
    case Sentence::Kind::AtLeastOnce: {
      const FormulaId mem = p(memory_name(s, b), false), next = p(memory_name(s, b), true);
      add(Part::SysInit, f.negate(mem), origin);
      add(Part::SysSafety, f.iff(next, f.disj(mem, tr(s.body, b, false, s))), origin);
      add(Part::SysLiveness, mem, origin);
      return;
    }
    case Sentence::Kind::Ltl: {
      const bool liveness = s.ltl_part == Sentence::LtlPart::Liveness;
      const FormulaId x = tr(s.body, b, liveness, s);
      const Support sup = support(f, x);
      auto all_inputs = [&](const std::vector<VarId>& vs) {
        return std::all_of(vs.begin(), vs.end(), [&](VarId v) { return spec_.is_input(v); });
      };
      switch (s.ltl_part) {
        case Sentence::LtlPart::Init:
          if (!sup.next.empty()) fail(s, "an initial condition cannot use next()");
          add(all_inputs(sup.current) && !sup.current.empty() ? Part::EnvInit : Part::SysInit, x, origin);
          return;
        case Sentence::LtlPart::Safety: {
          // An assumption constrains the next sensor values (or only sensors).
          const bool env = all_inputs(sup.next) &&
                           (!sup.next.empty() || (!sup.current.empty() && all_inputs(sup.current)));
          add(env ? Part::EnvSafety : Part::SysSafety, x, origin);
          return;
        }
        case Sentence::LtlPart::Liveness:
          add(all_inputs(sup.current) && !sup.current.empty() ? Part::EnvLiveness : Part::SysLiveness, x, origin);
          return;
      }
      return;
    }
    case Sentence::Kind::Rule: break;
  }
  for (const auto& r : s.requirements) {
    const bool liveness = r.kind == Requirement::Kind::Liveness;
    FormulaId body = f.constant(true);
    bool env = false;
    switch (r.kind) {
      case Requirement::Kind::Safety:
      case Requirement::Kind::Liveness:
        body = tr(r.body, b, liveness, s);
        env = sensors_only(r.body);
        break;
      case Requirement::Kind::Stay: body = stay(); break;
      case Requirement::Kind::StayAtGoal: body = f.implies(tr(r.body, b, true, s), stay()); break;
      case Requirement::Kind::AddToGroup:
      case Requirement::Kind::RemoveFromGroup: {
        const bool add_member = r.kind == Requirement::Kind::AddToGroup;
        for (const auto& a : m_.group_actions)
          if (a.group == r.group && a.add == add_member) body = p(a.output, true);
        break;
      }
    }
    FormulaId x = body;
    if (s.link != Sentence::Link::None) {
      const FormulaId c = tr(s.condition, b, liveness, s);
      switch (s.link) {
        case Sentence::Link::If: x = f.implies(c, body); break;
        case Sentence::Link::Unless: x = f.implies(f.negate(c), body); break;
        case Sentence::Link::Iff: x = f.iff(c, body); break;
        case Sentence::Link::None: break;
      }
    }
    if (liveness) {
      add(env ? Part::EnvLiveness : Part::SysLiveness, x, origin);
    } else {
      if (env) check_env_safety(x);
      add(env ? Part::EnvSafety : Part::SysSafety, x, origin);
    }
  }
}

Spec Translator::run() {
  spec_.name = m_.name;
  resolve_groups();
  declare_variables();
  add_region_constraints();
  for (const auto& s : m_.sentences) translate_sentence(s);
  return std::move(spec_);
}

}  // namespace

Spec translate(const Mission& mission, const GroupContents& groups, const TranslateOptions& options) {
  return Translator(mission, groups, options).run();
}

}  // namespace gr1x
