// A robot's control loop on gr1x::Executor: the paper's mailbot patrols, a
// letter for alice (office r1) arrives, the mission grows, the robot
// resynthesizes and delivers it. Usage: mailbot_loop [MISSION.spec]
#include <cstdio>
#include <exception>
#include <string>

#include "gr1x/executor.hpp"

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "data/ltlmop/mailbot/dynamicletters_simple.spec";
  try {
    gr1x::ExecutorCallbacks callbacks;
    callbacks.resynthesis_finished = [](const gr1x::ResynthesisReport& r) { std::printf("  %s\n", r.message.c_str()); };
    callbacks.callback_failed = [](const gr1x::CallbackFailure& f) {
      std::printf("  callback %s failed: %s\n", f.callback.c_str(), f.what.c_str());
    };
    gr1x::Executor robot(gr1x::load_mission(path), {}, callbacks);  // solves the mission as declared

    gr1x::SensorReadings sensors = {{"newLetter", false}};
    gr1x::StepResult r = robot.start(sensors, "mailRoom");
    bool carrying = false, delivered = false;
    for (int t = 1; t <= 40 && !delivered; ++t) {
      // What the robot's sensors say now. At step 5 a letter arrives: the
      // trigger sensor rises and the letter carries its recipient and office.
      std::vector<gr1x::Arrival> arrivals;
      sensors["newLetter"] = t == 5;
      if (t == 5) {
        arrivals.push_back({"Letters", "alice", {{"Offices", "r1"}}, {{"alice", true}}});
        sensors["alice"] = carrying = true;
      }
      if (carrying && r.region == "r1") sensors["alice"] = carrying = false, delivered = true;
      r = robot.step(sensors, arrivals);  // blocks while the grown mission is solved
      std::string actions;
      for (std::string_view a : r.actions) actions += " " + std::string(a);
      std::printf("step %2llu  %-9s goal %u%s%s\n", static_cast<unsigned long long>(r.step), std::string(r.region).c_str(),
                  r.goal, actions.empty() ? "" : ("  [" + actions.substr(1) + "]").c_str(),
                  r.resynthesized ? "  (new strategy)" : "");
    }
    std::printf(delivered ? "delivered alice's letter to r1\n" : "the letter was not delivered\n");
    return delivered ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mailbot_loop: %s\n", e.what());
    return 2;
  }
}
