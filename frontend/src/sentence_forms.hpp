// The forms of Structured English sentences, as one table: each entry says
// how a sentence of that form is recognized, how it is parsed, and what it
// translates to. Adding a sentence form is adding one entry (and its three
// functions, in the forms_*.cpp file of its family).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "gr1x/mission.hpp"

namespace gr1x {

class SentenceParser;
class Translator;
using Binding = std::map<std::string, std::size_t>;

struct SentenceForm {
  // The pattern (`If C then R`): form_name(), and the list of forms an
  // unrecognized sentence is told about.
  const char* pattern;
  // Declarations (groups, correspondences) are read in a first pass over
  // the spec, so that sentences may use groups declared further down.
  bool declaration = false;
  // If / iff / unless: a sentence that matches two such forms is ambiguous.
  bool conflicts = false;
  // The words the form starts with, which its matcher checks first; {}
  // when the matcher looks elsewhere (`… is set on …`).
  std::vector<std::string> first_words;
  // Whether the sentence has this form; nullptr: never recognized from
  // Structured English (LTL conjuncts come from parse_ltl).
  bool (*matches)(const SentenceParser& p, const SentenceForm& self) = nullptr;
  // Parses the sentence into the mission (a Sentence, a group, …).
  void (*parse)(SentenceParser& p, const SentenceForm& self) = nullptr;
  // Declares the variables the form introduces, once per copy (optional).
  void (*declare)(Translator& t, const Sentence& s, const Binding& b) = nullptr;
  // Adds the formulas of one copy of the sentence (nullptr: declarations).
  void (*translate)(Translator& t, const Sentence& s, const Binding& b) = nullptr;
};

// Whether the sentence's first word is one of the form's first_words.
bool starts_with_first_word(const SentenceParser& p, const SentenceForm& form);

// Every form, in the order they are tried: the first that matches a
// sentence is its form.
const std::vector<SentenceForm>& sentence_forms();
// Parses one sentence (declarations: only in the first pass).
void parse_sentence(SentenceParser& p, bool declaration_pass);
// The forms pure LTL conjuncts take (parse_ltl).
const SentenceForm& ltl_conjunct_form();
const SentenceForm& follow_target_form();

// ---------------------------------------------------------------- the forms' functions
// forms_declarations.cpp
bool match_group(const SentenceParser&, const SentenceForm&);
void parse_group(SentenceParser&, const SentenceForm&);
bool match_correspondence(const SentenceParser&, const SentenceForm&);
void parse_correspondence(SentenceParser&, const SentenceForm&);
// forms_init.cpp
bool match_env_init(const SentenceParser&, const SentenceForm&);
void parse_env_init(SentenceParser&, const SentenceForm&);
void translate_env_init(Translator&, const Sentence&, const Binding&);
bool match_robot_init(const SentenceParser&, const SentenceForm&);
void parse_robot_init(SentenceParser&, const SentenceForm&);
void translate_robot_init(Translator&, const Sentence&, const Binding&);
// forms_memory.cpp
bool match_set_reset(const SentenceParser&, const SentenceForm&);
void parse_set_reset(SentenceParser&, const SentenceForm&);
void translate_set_reset(Translator&, const Sentence&, const Binding&);
bool match_toggle(const SentenceParser&, const SentenceForm&);
void parse_toggle(SentenceParser&, const SentenceForm&);
void translate_toggle(Translator&, const Sentence&, const Binding&);
bool match_after_each(const SentenceParser&, const SentenceForm&);
void parse_after_each(SentenceParser&, const SentenceForm&);
void translate_after_each(Translator&, const Sentence&, const Binding&);
bool match_at_least_once(const SentenceParser&, const SentenceForm&);
void parse_at_least_once(SentenceParser&, const SentenceForm&);
void translate_at_least_once(Translator&, const Sentence&, const Binding&);
void declare_memory(Translator&, const Sentence&, const Binding&);
// forms_rules.cpp
bool match_if_then(const SentenceParser&, const SentenceForm&);
void parse_if_then(SentenceParser&, const SentenceForm&);
void translate_if_then(Translator&, const Sentence&, const Binding&);
bool match_iff(const SentenceParser&, const SentenceForm&);
void parse_iff(SentenceParser&, const SentenceForm&);
void translate_iff(Translator&, const Sentence&, const Binding&);
bool match_unless(const SentenceParser&, const SentenceForm&);
void parse_unless(SentenceParser&, const SentenceForm&);
void translate_unless(Translator&, const Sentence&, const Binding&);
bool match_requirement(const SentenceParser&, const SentenceForm&);
void parse_requirement_sentence(SentenceParser&, const SentenceForm&);
void translate_requirement(Translator&, const Sentence&, const Binding&);
// forms_ltl.cpp
void translate_ltl(Translator&, const Sentence&, const Binding&);
void translate_follow_target(Translator&, const Sentence&, const Binding&);

}  // namespace gr1x
