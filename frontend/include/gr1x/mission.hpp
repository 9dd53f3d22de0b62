// The mission model: what a parsed .spec says, before any formula is built.
//
// A Mission holds the propositions, the region map, the declared groups and
// correspondences, and one Sentence per line of the specification (an AST;
// gr1x/structured_english.hpp parses and translates it). GroupContents is
// the part that changes at run time: which members each group has right now.
// The executor keeps one Mission and one GroupContents, grows the groups
// (add_to_group, set_partner, default_member_name) and translates again.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gr1x/error.hpp"
#include "gr1x/regions.hpp"

namespace gr1x {

enum class PropKind { Sensor, Action, Custom, Region };
const char* to_string(PropKind kind);
std::string with_article(PropKind kind);  // "a sensor", "an action", …

// ---------------------------------------------------------------- names

// What a proposition (sensor, action, custom, region or group member) may be
// called: an identifier — an ASCII letter or `_`, then ASCII letters, digits
// and `_` — because that is what a sentence's words are made of; and not
// one of the words the sentences are built from (and, or, not, if, then,
// unless, iff, true, false, any, all, each, you, robot), whatever its case.
// Such a name is also a slugsin token and a JSON string as it is.
// Returns "" for a good name, otherwise why it is not one ("it contains a
// space", "'and' is a word of the sentences").
std::string proposition_name_error(std::string_view name);

// ---------------------------------------------------------------- sentences

// A condition or requirement expression. Atoms carry their tense: `next`
// means the present tense of the sentence (the next step); liveness
// translation drops it.
struct Expr {
  enum class Kind {
    True, False,
    Prop,           // name = declared spelling
    Not, And, Or, Implies, Iff,
    Any, All, Each,  // name = group (declared spelling)
    Corresponding,   // `the corresponding G`, name = G
    StartOf, EndOf,  // args[0] is a Prop
    Stay,            // the robot's region does not change (LTL's STAY_THERE)
    TargetStays,     // the followed target's region bits do not change (TARGET_IS_STATIONARY)
  };
  Kind kind = Kind::True;
  bool next = false;
  std::string name;
  std::vector<Expr> args;
  SourceLocation where;
};

// One requirement of a sentence (`visit R`, `do a`, `stay there`, …).
struct Requirement {
  enum class Kind {
    Safety,           // [](… -> body) over next values
    Liveness,         // []<>(… -> body), next dropped
    Stay,             // the region does not change
    StayAtGoal,       // `go to φ and stay there`: [](… -> (φ -> stay))
    AddToGroup,       // the action `_add_to_<group>`
    RemoveFromGroup,  // the action `_remove_from_<group>`
  };
  Kind kind = Kind::Safety;
  Expr body;          // Safety, Liveness, StayAtGoal
  std::string group;  // Add/RemoveFromGroup: declared group name
  bool split_all = false;  // Liveness `visit all G`: one goal per member
  SourceLocation where;    // its first word
};

// One form of sentence (`If C then R`, `p is set on S and reset on R`, …).
// The forms, with how each is recognized, parsed and translated, are one
// table in the front end (frontend/src/sentence_forms.cpp).
struct SentenceForm;

struct Sentence {
  enum class InitWith { Formula, False, True };
  enum class LtlPart { Init, Safety, Liveness };
  // Which side a pure-LTL conjunct belongs to: above LTLMoP's separator line
  // (`--`) the assumptions, below it the guarantees; without one, the
  // propositions it names decide.
  enum class LtlSide { Inferred, Assumption, Guarantee };

  const SentenceForm* form = nullptr;  // never null in a parsed Mission
  SourceLocation where;
  std::string text;  // the sentence as written

  // What the form read. Unused fields keep their defaults.
  Expr condition;  // rules: C; set/reset: S; toggle: T; after each time: C
  std::vector<Requirement> requirements;  // rules
  Expr body;       // init: φ; set/reset, toggle: the proposition (Prop, or Each G);
                   // after each / at least once: the goal; LTL: the formula
  Expr reset;      // set/reset: R
  Expr start;      // robot init: where it starts (`starts in …`); True if not said
  std::string prop;  // after each / at least once: the memory proposition
  InitWith init_with = InitWith::Formula;
  LtlPart ltl_part = LtlPart::Init;
  LtlSide ltl_side = LtlSide::Inferred;
};

// The name of a sentence's form, e.g. "If C then R" ("?" without a form).
const char* form_name(const Sentence& sentence);

// ---------------------------------------------------------------- propositions and groups

struct Proposition {
  std::string name;  // declared spelling
  PropKind kind;
  SourceLocation where;  // its declaration (a .spec line, or the region file)
};

struct GroupDecl {
  std::string name;  // declared spelling
  std::vector<std::string> members;
  SourceLocation where;
  std::string text;
  // Kind the sentences imply for members that name no proposition yet
  // (`you are sensing any G` → Sensor); Action when nothing says otherwise.
  PropKind usage = PropKind::Action;
  bool usage_known = false;
};

// `G correspond to H` (groups, by position) or `a, b correspond to x, y`.
struct CorrespondenceDecl {
  std::string from, to;  // group names; empty for proposition pairs
  std::vector<std::pair<std::string, std::string>> pairs;  // proposition pairs
  SourceLocation where;
  std::string text;
};

// The open-world actions a mission uses, for the executor: one per group
// and direction, whichever sentence forms use them.
struct GroupAction {
  std::string output;  // e.g. `_add_to_letters`
  std::string group;   // declared group name
  bool add = true;     // false: remove from group
};

// Group contents at one moment. Keys are declared group names; members keep
// their order, which is what positional correspondence pairs.
struct GroupContents {
  std::map<std::string, std::vector<std::string>> members;
  // Group correspondences (from, to), copied from the mission so that the
  // helpers below can keep corresponding groups aligned.
  std::vector<std::pair<std::string, std::string>> correspondences;

  const std::vector<std::string>& of(const std::string& group) const;
  // Appends `member` (no-op if already present).
  void add_to_group(const std::string& group, const std::string& member);
  // Removes `member` and, from each group G corresponds to, the member at
  // the same position. Returns false when `member` was not in the group.
  bool remove_from_group(const std::string& group, const std::string& member);
  // Makes `partner` the partner of `member` (added to `group` if absent) in
  // `partner_group`, by position. Throws gr1x::Error (Usage) when the
  // earlier members of `group` have no partners yet.
  void set_partner(const std::string& group, const std::string& member,
                   const std::string& partner_group, const std::string& partner);
};

// The default name of a new member of `group` (paper's naming scheme
// `<group singular><n>`, lower case: `letter1`, `letter2`, …), the first
// that no group of `contents` holds yet.
std::string default_member_name(const std::string& group, const GroupContents& contents);

// ---------------------------------------------------------------- the mission

struct Mission {
  std::string name;  // the file name
  std::string file;  // the path, for messages
  std::vector<Proposition> propositions;  // enabled sensors, actions, customs, regions
  std::vector<std::string> disabled;      // disabled sensors and actions
  RegionMap regions;
  bool ltl = false;  // `parser: ltl`
  std::vector<GroupDecl> groups;
  std::vector<CorrespondenceDecl> correspondences;
  std::vector<Sentence> sentences;
  std::vector<GroupAction> group_actions;
  // Fresh memory propositions of `after each time` / `at least once`.
  std::vector<std::string> memory_props;

  GroupContents initial_groups() const;
  // Declared spelling of a group, matched case-insensitively and with
  // plural/singular forms (`Letter` finds `Letters`); nullptr if none.
  const GroupDecl* find_group(const std::string& name) const;
  // Declared proposition, case-insensitively; nullptr if none.
  const Proposition* find_prop(const std::string& name) const;
};

}  // namespace gr1x
