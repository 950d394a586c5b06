// What the launcher makes of its children's exits: the messages, a failed start, the servers
// last, the end sequence, hosts left cut off, the exit code.
#include "tools/launch/run_watch.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>

namespace erc::launch {
namespace {

constexpr int exited(int code) { return W_EXITCODE(code, 0); }
constexpr int killed(int sig) { return W_EXITCODE(0, sig); }

enum Child { kServer, kWorld, kAgent0, kAgent1, kCut, kHeal, kMonitor };

SwarmProcess process(const std::string& name, Role role, std::size_t step = 0, bool killed_by_plan = false) {
  SwarmProcess p;
  p.name = name;
  p.role = role;
  p.step = step;
  p.killed_by_plan = killed_by_plan;
  return p;
}

RunWatch watch() {
  HostFaultPlan plan;
  plan.steps = {{4.0, 0, 2, true, 1.0}, {9.0, 0, 2, false, 1.0}};
  plan.acting_host = 0;
  return RunWatch({process("erc-discovery 0", Role::kServer), process("erc-world", Role::kWorld),
                   process("erc-agent 0", Role::kAgent), process("erc-agent 1", Role::kAgent, 0, true),
                   process("erc-fault cut-host right (faults.hosts[0])", Role::kHostFault, 0),
                   process("erc-fault heal-host right (faults.hosts[0])", Role::kHostFault, 1),
                   process("erc-monitor", Role::kMonitor)},
                  plan);
}

Note error(const std::string& text) { return {log::Level::err, text}; }
Note info(const std::string& text) { return {log::Level::info, text}; }

TEST(RunWatch, DescribesWaitStatuses) {
  EXPECT_EQ(describe_exit(exited(2)), "exited with code 2");
  EXPECT_EQ(describe_exit(killed(SIGKILL)), "killed by signal 9 (Killed)");
  EXPECT_EQ(describe_exit(W_STOPCODE(SIGSTOP)), "stopped");
}

TEST(RunWatch, AnAgentThatCannotStartFailsTheStart) {
  RunWatch w = watch();
  const RunWatch::Verdict v = w.exited(kAgent0, exited(2), 1.0);
  EXPECT_EQ(v.note, error("erc-agent 0 exited with code 2"));
  EXPECT_TRUE(v.fail_start);
  EXPECT_FALSE(w.running(kAgent0));
  EXPECT_TRUE(w.running(kAgent1));
  w.exited(kWorld, exited(0), 2.0);
  EXPECT_EQ(w.exit_code(), 2);
}

TEST(RunWatch, AnAgentThatDiesMidRunIsForTheWorldToNotice) {
  RunWatch w = watch();
  const RunWatch::Verdict v = w.exited(kAgent0, killed(SIGSEGV), 1.0);
  EXPECT_EQ(v.note, error("erc-agent 0 killed by signal 11 (Segmentation fault)"));
  EXPECT_FALSE(v.fail_start);
  // Killed as faults.processes plans: no failure.
  EXPECT_EQ(w.exited(kAgent1, killed(SIGKILL), 1.0).note, info("erc-agent 1 killed by signal 9 (Killed) (faults.processes)"));
  // Once the world has ended the run, the others' ends are no news.
  RunWatch after = watch();
  EXPECT_FALSE(after.exited(kWorld, exited(1), 1.0).note);
  const RunWatch::Verdict late = after.exited(kAgent0, exited(2), 1.5);
  EXPECT_FALSE(late.note);
  EXPECT_FALSE(late.fail_start);
  EXPECT_EQ(after.exit_code(), 1);
}

TEST(RunWatch, AServerThatCannotStartFailsTheStart) {
  RunWatch w = watch();
  const RunWatch::Verdict v = w.exited(kServer, exited(2), 0.5);
  EXPECT_EQ(v.note, error("erc-discovery 0 exited with code 2"));
  EXPECT_TRUE(v.fail_start);
  // One that dies later: news, but its backup goes on.
  RunWatch later = watch();
  const RunWatch::Verdict dead = later.exited(kServer, killed(SIGKILL), 5.0);
  EXPECT_EQ(dead.note, error("erc-discovery 0 killed by signal 9 (Killed)"));
  EXPECT_FALSE(dead.fail_start);
}

TEST(RunWatch, TheServersGoLast) {
  RunWatch w = watch();
  for (int c : {kWorld, kAgent0, kAgent1, kCut, kHeal}) {
    EXPECT_TRUE(w.servers_to_stop().empty());
    w.exited(c, exited(0), 1.0);
  }
  EXPECT_TRUE(w.servers_to_stop().empty());  // the dashboard still runs
  w.exited(kMonitor, exited(0), 1.0);
  EXPECT_EQ(w.servers_to_stop(), std::vector<int>{kServer});
  EXPECT_TRUE(w.servers_to_stop().empty());  // once
  EXPECT_FALSE(w.exited(kServer, killed(SIGTERM), 2.0).note);
}

TEST(RunWatch, TheEndSequence) {
  RunWatch w = watch();
  EXPECT_EQ(w.due(100.0).swarm_signal, 0);
  EXPECT_EQ(w.poll_ms(), 20);
  w.exited(kWorld, exited(0), 10.0);
  EXPECT_EQ(w.poll_ms(), 2);
  EXPECT_EQ(w.due(13.0).swarm_signal, 0);
  EXPECT_EQ(w.due(13.1).swarm_signal, SIGTERM);
  EXPECT_EQ(w.due(13.2).swarm_signal, 0);
  EXPECT_EQ(w.due(15.1).swarm_signal, SIGKILL);
  EXPECT_EQ(w.due(15.2).swarm_signal, 0);
  EXPECT_EQ(w.due(17.9).stop_child, -1);
  EXPECT_EQ(w.due(18.1).stop_child, kMonitor);  // as long as it is there
  EXPECT_EQ(w.due(18.2).stop_child, kMonitor);
  EXPECT_TRUE(w.exited(kMonitor, killed(SIGTERM), 18.3).monitor_closed);
  EXPECT_FALSE(w.exited(kMonitor, killed(SIGTERM), 18.3).note);
  EXPECT_EQ(w.due(18.4).stop_child, -1);
  EXPECT_EQ(w.exit_code(), 0);
}

TEST(RunWatch, TheDashboardClosedEarly) {
  RunWatch w = watch();
  const RunWatch::Verdict v = w.exited(kMonitor, exited(0), 3.0);
  EXPECT_TRUE(v.monitor_closed);
  EXPECT_EQ(v.note, info("monitor closed; the run goes on"));
}

TEST(RunWatch, HostsThatMayStillBeCutOff) {
  RunWatch w = watch();
  w.exited(kCut, exited(0), 4.1);
  EXPECT_EQ(w.hosts_maybe_cut(), std::set<int>{2});
  EXPECT_EQ(w.exited(kHeal, exited(1), 9.1).note, error("erc-fault heal-host right (faults.hosts[0]) exited with code 1"));
  EXPECT_EQ(w.hosts_maybe_cut(), std::set<int>{2});  // the heal failed
  RunWatch healed = watch();
  healed.exited(kCut, exited(0), 4.1);
  EXPECT_FALSE(healed.exited(kHeal, exited(0), 9.1).note);
  EXPECT_TRUE(healed.hosts_maybe_cut().empty());
  // A cut-off that failed may have cut all the same; once the run is over it is no error.
  RunWatch interrupted = watch();
  EXPECT_TRUE(interrupted.interrupted());
  EXPECT_FALSE(interrupted.interrupted());  // forwarded once
  EXPECT_EQ(interrupted.exited(kCut, killed(SIGINT), 2.0).note,
            info("erc-fault cut-host right (faults.hosts[0]): not carried out, the run ended first"));
  EXPECT_EQ(interrupted.hosts_maybe_cut(), std::set<int>{2});
}

TEST(RunWatch, RestartedAgents) {
  RunWatch w = watch();
  EXPECT_EQ(w.adopted_exited(4242, exited(2)), error("a restarted agent (pid 4242) exited with code 2"));
  EXPECT_FALSE(w.adopted_exited(4242, exited(0)));
  w.exited(kWorld, exited(0), 1.0);
  EXPECT_FALSE(w.adopted_exited(4242, killed(SIGKILL)));
}

TEST(RunWatch, ExitCodes) {
  RunWatch none = watch();
  EXPECT_EQ(none.exit_code(), 2);  // the world never ended
  RunWatch world_killed = watch();
  EXPECT_EQ(world_killed.exited(kWorld, killed(SIGKILL), 1.0).note, error("erc-world killed by signal 9 (Killed)"));
  EXPECT_EQ(world_killed.exit_code(), 1);
  RunWatch interrupted = watch();
  interrupted.interrupted();
  interrupted.exited(kWorld, killed(SIGINT), 1.0);
  EXPECT_EQ(interrupted.exit_code(), 130);
  RunWatch summary_written = watch();
  summary_written.interrupted();
  summary_written.exited(kWorld, exited(130), 1.0);
  EXPECT_EQ(summary_written.exit_code(), 130);
}

}  // namespace
}  // namespace erc::launch
