// Declarations: `Group G is a, b, c` / `Group G is empty`, and
// `G correspond to H` / `a, b correspond to x, y`. They add to the mission's
// groups and correspondences and translate to nothing themselves.
#include <optional>

#include "sentence_forms.hpp"
#include "sentence_parser.hpp"

namespace gr1x {

bool match_group(const SentenceParser& p, const SentenceForm& self) { return starts_with_first_word(p, self); }

void parse_group(SentenceParser& p, const SentenceForm& self) {
  Mission& m = p.mission();
  if (p.size() < 4 || (p.word(2) != "is" && p.word(2) != "are"))
    p.fail(0, "expected 'Group NAME is a, b, c' or 'Group NAME is empty'");
  GroupDecl g;
  g.name = p.token(1);
  const Sentence s = p.make(self);
  g.where = s.where;
  g.text = s.text;
  if (m.find_group(g.name)) p.fail(1, "group '" + g.name + "' is declared twice");
  if (!(p.size() == 4 && p.word(3) == "empty")) {
    g.members = p.name_list(3, p.size());
    std::optional<PropKind> kind;
    std::string first;
    for (std::size_t i = 3; i < p.size(); ++i) {
      if (p.word(i) == "," || p.word(i) == "and") continue;
      const Proposition& prop = p.prop_at(i);
      const PropKind k = prop.kind == PropKind::Custom ? PropKind::Action : prop.kind;
      if (kind && *kind != k)
        p.fail(i, "group '" + g.name + "' mixes kinds: '" + first + "' is " + with_article(*kind) + ", '" +
                      prop.name + "' is " + with_article(prop.kind));
      if (!kind) kind = k, first = prop.name;
    }
    for (auto& member : g.members) member = m.find_prop(member)->name;
    g.usage = *kind;
    g.usage_known = true;
  }
  m.groups.push_back(std::move(g));
}

namespace {
std::size_t correspond_at(const SentenceParser& p) {
  std::size_t c = std::string::npos;
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    if ((p.word(i) == "correspond" || p.word(i) == "corresponds") && p.word(i + 1) == "to") c = i;
  return c;
}
}  // namespace

bool match_correspondence(const SentenceParser& p, const SentenceForm&) {
  return correspond_at(p) != std::string::npos;
}

void parse_correspondence(SentenceParser& p, const SentenceForm& self) {
  Mission& m = p.mission();
  const std::size_t c = correspond_at(p);
  const Sentence s = p.make(self);
  CorrespondenceDecl d;
  d.where = s.where;
  d.text = s.text;
  const auto left = p.name_list(0, c), right = p.name_list(c + 2, p.size());
  const GroupDecl* gl = left.size() == 1 ? m.find_group(left[0]) : nullptr;
  const GroupDecl* gr = right.size() == 1 ? m.find_group(right[0]) : nullptr;
  if (gl && gr) {
    d.from = gl->name;
    d.to = gr->name;
  } else {
    if (left.size() != right.size())
      p.fail(c, "'" + s.text + "' pairs " + std::to_string(left.size()) + " propositions with " +
                    std::to_string(right.size()));
    std::size_t li = 0, ri = c + 2;
    for (std::size_t k = 0; k < left.size(); ++k) {
      while (p.word(li) == "," || p.word(li) == "and") ++li;
      while (p.word(ri) == "," || p.word(ri) == "and") ++ri;
      std::string a = p.prop_at(li).name;  // copied before the next lookup may grow the list
      std::string x = p.prop_at(ri).name;
      d.pairs.push_back({std::move(a), std::move(x)});
      ++li, ++ri;
    }
  }
  m.correspondences.push_back(std::move(d));
}

}  // namespace gr1x
