// Strategy formats: slugs' exact layout, round trips, malformed input.
#include <gtest/gtest.h>

#include <algorithm>

#include "gr1x/slugsin.hpp"
#include "gr1x/strategy.hpp"
#include "gr1x/strategy_io.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

Strategy tiny() {
  Strategy st;
  st.inputs = {"a"};
  st.outputs = {"b"};
  st.add_node({false, true}, 0, Strategy::kInitial);
  st.add_node({true, true}, 1);
  st.succ = {0, 1, 0};
  st.succ_begin = {0, 2, 3};
  return st;
}

Spec tiny_spec() {
  Spec s;
  s.add_input("a");
  s.add_output("b");
  return s;
}

TEST(StrategyIo, SlugsJsonLayoutIsByteForByte) {
  EXPECT_EQ(strategy_to_string(tiny(), StrategyFormat::SlugsJson),
            "{\"version\": 0,\n \"slugs\": \"0.0.1\",\n\n \"variables\": [\"a\", \"b\"],\n\n \"nodes\": {\n"
            "\"0\": {\n\t\"rank\": 0,\n\t\"state\": [0, 1],\n\t\"trans\": [0, 1]\n},\n\n"
            "\"1\": {\n\t\"rank\": 1,\n\t\"state\": [1, 1],\n\t\"trans\": [0]\n}\n\n}}\n");
}

TEST(StrategyIo, AutLayoutIsByteForByte) {
  EXPECT_EQ(strategy_to_string(tiny(), StrategyFormat::Aut),
            "State 0 with rank 0 -> <a:0, b:1>\n\tWith successors : 0, 1\n"
            "State 1 with rank 1 -> <a:1, b:1>\n\tWith successors : 0\n");
}

void expect_same(const Strategy& a, const Strategy& b, bool initial_marks) {
  EXPECT_EQ(a.inputs, b.inputs);
  EXPECT_EQ(a.outputs, b.outputs);
  ASSERT_EQ(a.num_nodes(), b.num_nodes());
  for (Strategy::NodeId n = 0; n < a.num_nodes(); ++n)
    for (VarId v = 0; v < a.num_vars(); ++v) ASSERT_EQ(a.value(n, v), b.value(n, v));
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_EQ(a.succ, b.succ);
  EXPECT_EQ(a.succ_begin, b.succ_begin);
  if (initial_marks) {
    EXPECT_EQ(a.initial_nodes(), b.initial_nodes());
  }
}

TEST(StrategyIo, CorpusStrategiesRoundTripInEveryReadableFormat) {
  for (const char* name : {"slugs/water_reservoir.slugsin", "slugs/unrealizable1.slugsin"}) {
    const Spec spec = read_slugsin_file(test::data_path(name));
    const GameGraph game = build_game(spec);
    const Solution sol = make_engine("sequential")->solve(game, SolveOptions{1, {}});
    const Verdict v = decide(game, sol.winning, Semantics::Standard);
    StrategyOptions opt;
    opt.spec = &spec;
    const Strategy st = v.realizable ? extract_strategy(game, sol.winning, Semantics::Standard, "sequential", opt)
                                     : extract_counter_strategy(game, sol.winning, Semantics::Standard, "", opt);
    ASSERT_GT(st.num_nodes(), 0u);
    for (StrategyFormat f : {StrategyFormat::Gr1xJson, StrategyFormat::SlugsJson, StrategyFormat::Aut}) {
      const std::string text = strategy_to_string(st, f);
      const Strategy back = parse_strategy(text, "x", &spec);
      expect_same(st, back, f == StrategyFormat::Gr1xJson);
      EXPECT_EQ(strategy_to_string(back, f), text) << name << " " << to_string(f);
    }
    EXPECT_NE(strategy_to_string(st, StrategyFormat::Dot).find("digraph"), std::string::npos);
  }
}

TEST(StrategyIo, MalformedInputIsAnInputError) {
  const Spec spec = tiny_spec();
  for (const char* text : {"{", "{\"variables\": [\"a\"], \"nodes\": {}}", "[1, 2]", "hello",
                           "State 0 with rank 0 -> <a:0, b:1>\n",
                           "State 0 with rank 0 -> <a:0, b:2>\n\tWith successors : 0\n",
                           "State 0 with rank 0 -> <a:0, b:1>\n\tWith successors : 7\n",
                           "State 1 with rank 0 -> <a:0, b:1>\n\tWith successors : 0\n",
                           "State x with rank 0 -> <a:0, b:1>\n\tWith successors : 0\n",
                           "{\"version\": 0, \"variables\": [\"a\", \"b\"], \"nodes\": {\"0\": {\"rank\": -1, "
                           "\"state\": [0, 1], \"trans\": []}}}",
                           "{\"format\": \"gr1x-strategy\", \"inputs\": [\"a\"], \"outputs\": [\"b\"], \"nodes\": "
                           "[{\"id\": 0, \"goal\": 0, \"state\": [0], \"trans\": []}]}"}) {
    try {
      parse_strategy(text, "bad.aut", &spec);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input) << text;
      EXPECT_NE(std::string(e.what()).find("bad.aut"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(parse_strategy(strategy_to_string(tiny(), StrategyFormat::Aut), "x", nullptr), Error);
}

TEST(StrategyIo, TheTableNamesEachFormatOnceAndDetectsWhatItWrites) {
  const Spec spec = tiny_spec();
  std::vector<std::string> names;
  for (const auto& f : strategy_formats()) {
    SCOPED_TRACE(f.name);
    names.emplace_back(f.name);
    EXPECT_EQ(parse_strategy_format(f.name), f.format);
    EXPECT_STREQ(to_string(f.format), f.name);
    EXPECT_EQ(find_strategy_format(f.name), &f);
    EXPECT_EQ(&format_info(f.format), &f);
    ASSERT_FALSE(f.extensions.empty());
    for (const char* ext : f.extensions) EXPECT_EQ(strategy_format_for_path(std::string("dir/x") + ext), f.format);
    EXPECT_NE(std::string(f.description), "");
    EXPECT_EQ(f.read == nullptr, f.detect == nullptr);  // what can be read can be recognised
    if (!f.read) continue;
    // The first detector that claims the writer's text is this format's.
    const std::string text = strategy_to_string(tiny(), f.format);
    const StrategyFormatInfo* claimed = nullptr;
    for (const auto& g : strategy_formats())
      if (g.detect && g.detect(text)) {
        claimed = &g;
        break;
      }
    EXPECT_EQ(claimed, &f);
    const Strategy back = f.read(text, StrategyReadOptions{"x", &spec});
    EXPECT_EQ(back.num_nodes(), 2u);
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
  EXPECT_EQ(strategy_format_names("|"), "gr1x-json|slugs-json|aut|dot");
  EXPECT_EQ(find_strategy_format("xml"), nullptr);
}

TEST(StrategyIo, FormatFromPath) {
  EXPECT_EQ(strategy_format_for_path("a.slugs.json"), StrategyFormat::SlugsJson);
  EXPECT_EQ(strategy_format_for_path("a.json"), StrategyFormat::Gr1xJson);
  EXPECT_EQ(strategy_format_for_path("a.aut"), StrategyFormat::Aut);
  EXPECT_EQ(strategy_format_for_path("a.gv"), StrategyFormat::Dot);
  EXPECT_THROW(strategy_format_for_path("a.txt"), Error);
  EXPECT_THROW(parse_strategy_format("xml"), Error);
}

}  // namespace
}  // namespace gr1x
