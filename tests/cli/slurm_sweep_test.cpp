// `sweep --slurm` against a real single-node Slurm (Debian's slurm-wlm): the test writes a minimal
// slurm.conf into a temp folder, starts slurmctld and slurmd itself (no systemd: CI runs as root
// in a chroot), submits a two-run smoke sweep, waits for it with a deadline, checks `report`, and
// stops the daemons. A daemon that cannot start fails the test with its log; nothing is skipped.
#include <gtest/gtest.h>
#include <pwd.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/vfs.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "tests/cli/program_runner.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;
using testing::fresh_temp_dir;
using testing::run_skipframe;

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Output of a shell command (stdout and stderr).
std::string capture(const std::string& command) {
  const fs::path file = fs::temp_directory_path() / ("skipframe_slurm_capture_" + std::to_string(::getpid()));
  const int status = std::system((command + " >" + file.string() + " 2>&1").c_str());
  std::string text = slurp(file);
  fs::remove(file);
  return (status == 0 ? "" : "[exit " + std::to_string(status) + "] ") + text;
}

std::string short_hostname() {
  char name[256] = {};
  ::gethostname(name, sizeof(name) - 1);
  std::string host = name;
  return host.substr(0, host.find('.'));
}

// slurmd initialises its cgroup plugin whatever the proctrack and task plugins, and fails when
// nothing is mounted on /sys/fs/cgroup: the case in a chroot whose /sys is a plain bind mount. As
// root, the test then mounts what slurmd's autodetection looks for, for its own lifetime: on a
// cgroup v1 (or hybrid) host a tmpfs with the named `systemd` hierarchy, on a v2 host the unified
// hierarchy (with cgroup.conf's IgnoreSystemd, as there is no systemd to ask). On a normal system
// /sys/fs/cgroup is mounted and nothing is touched.
class CgroupMountForSlurmd {
 public:
  explicit CgroupMountForSlurmd(const fs::path& conf_dir) {
    struct statfs info {};
    constexpr long kSysfsMagic = 0x62656572;
    if (::statfs("/sys/fs/cgroup", &info) != 0 || info.f_type != kSysfsMagic || ::geteuid() != 0) return;
    const bool v1_host = slurp("/proc/self/cgroup").find(":name=systemd:") != std::string::npos;
    if (v1_host) {
      if (::mount("cgroup_root", "/sys/fs/cgroup", "tmpfs", 0, "size=1m,mode=755") != 0) return;
      mounted_.push_back("/sys/fs/cgroup");
      fs::create_directories("/sys/fs/cgroup/systemd");
      if (::mount("cgroup", "/sys/fs/cgroup/systemd", "cgroup", 0, "none,name=systemd") == 0)
        mounted_.push_back("/sys/fs/cgroup/systemd");
    } else {
      if (::mount("cgroup2", "/sys/fs/cgroup", "cgroup2", 0, nullptr) != 0) return;
      mounted_.push_back("/sys/fs/cgroup");
      std::ofstream(conf_dir / "cgroup.conf") << "IgnoreSystemd=yes\n";
    }
  }
  ~CgroupMountForSlurmd() {
    for (auto it = mounted_.rbegin(); it != mounted_.rend(); ++it) ::umount2(it->c_str(), MNT_DETACH);
  }
  std::string describe() const {
    std::string text;
    for (const std::string& m : mounted_) text += "mounted for slurmd: " + m + "\n";
    return text;
  }

 private:
  std::vector<std::string> mounted_;
};

// A single-node cluster in `dir`: started by the constructor, stopped by the destructor.
class LocalSlurm {
 public:
  explicit LocalSlurm(const fs::path& dir) : dir_(dir), cgroups_((fs::create_directories(dir), dir)) {
    const std::string host = short_hostname();
    const std::string user = ::getpwuid(::geteuid())->pw_name;
    const int port = 20000 + ::getpid() % 20000;  // away from the defaults and from a parallel test
    fs::create_directories(dir / "state");
    fs::create_directories(dir / "spool");
    std::ofstream(dir / "slurm.conf")
        << "ClusterName=skipframe-test\n"
        // Addresses given: a chroot's /etc/hosts may not know this host's name, and every lookup
        // would wait for a resolver timeout.
        << "SlurmctldHost=" << host << "(127.0.0.1)\n"
        << "SlurmctldPort=" << port << "\nSlurmdPort=" << port + 1 << "\n"
        // auth/none still exists in Slurm 22.05 (Debian 12) and needs no munge key or daemon.
        << "AuthType=auth/none\nCredType=cred/none\n"
        << "SlurmUser=" << user << "\nSlurmdUser=" << user << "\n"
        << "StateSaveLocation=" << (dir / "state").string() << "\n"
        << "SlurmdSpoolDir=" << (dir / "spool").string() << "\n"
        << "SlurmctldPidFile=" << ctld_pid().string() << "\nSlurmdPidFile=" << slurmd_pid().string() << "\n"
        << "SlurmctldLogFile=" << (dir / "slurmctld.log").string() << "\n"
        << "SlurmdLogFile=" << (dir / "slurmd.log").string() << "\n"
        << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
        << "SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
        << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
        << "MpiDefault=none\nReturnToService=2\n"
        << "NodeName=" << host << " NodeAddr=127.0.0.1 CPUs=2 RealMemory=2000 State=UNKNOWN\n"
        << "PartitionName=debug Nodes=" << host << " Default=YES MaxTime=INFINITE State=UP\n";
    ::setenv("SLURM_CONF", (dir / "slurm.conf").c_str(), 1);  // for sbatch, squeue, sinfo: ours
    start_ = capture("slurmctld -f " + (dir / "slurm.conf").string()) + capture("slurmd -f " + (dir / "slurm.conf").string());
  }
  ~LocalSlurm() {
    for (const fs::path& pid_file : {slurmd_pid(), ctld_pid()}) {
      const std::string text = slurp(pid_file);
      if (text.empty()) continue;
      const pid_t pid = std::stoi(text);
      ::kill(pid, SIGTERM);
      for (int i = 0; i < 100 && ::kill(pid, 0) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (::kill(pid, 0) == 0) ::kill(pid, SIGKILL);
    }
    ::unsetenv("SLURM_CONF");
  }

  // Waits until the node is idle; false with `why` set when it does not come up.
  bool wait_until_idle(std::string& why) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
      if (capture("sinfo -h -o %T").find("idle") == 0) return true;
      if (slurp(dir_ / "slurmd.log").find("slurmd initialization failed") != std::string::npos) break;  // no use waiting
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    why = cgroups_.describe() + "starting: " + start_ + "\nsinfo: " + capture("sinfo") + "\nslurmctld.log:\n" + slurp(dir_ / "slurmctld.log") +
          "\nslurmd.log:\n" + slurp(dir_ / "slurmd.log");
    return false;
  }
  std::string logs() const { return slurp(dir_ / "slurmctld.log") + slurp(dir_ / "slurmd.log"); }

 private:
  fs::path ctld_pid() const { return dir_ / "slurmctld.pid"; }
  fs::path slurmd_pid() const { return dir_ / "slurmd.pid"; }
  fs::path dir_;
  CgroupMountForSlurmd cgroups_;  // before the daemons start; unmounted after they stop
  std::string start_;
};

TEST(SlurmSweep, ATwoRunSmokeSweepRunsAsAJobArrayAndReports) {
  const fs::path dir = fresh_temp_dir("slurm_sweep");
  const std::string found = capture("command -v slurmctld slurmd sbatch sinfo squeue");
  ASSERT_NE(found.rfind("[exit", 0), 0u) << "slurm-wlm is not installed (scripts/setup.sh installs it): " << found;
  LocalSlurm slurm(dir / "cluster");
  std::string why;
  ASSERT_TRUE(slurm.wait_until_idle(why)) << "the local Slurm did not start:\n" << why;

  const fs::path out = dir / "sweep";
  const auto submitted = run_skipframe("sweep --preset smoke --only task=cartpole-swingup --only method=sac --slurm "
                                       "--slurm-opt=--mem=400M --out " + out.string());
  ASSERT_EQ(submitted.exit_status, 0) << submitted.out << submitted.err;
  ASSERT_NE(submitted.out.find("submitted job "), std::string::npos) << submitted.out;

  const std::vector<std::string> runs = {"cartpole-swingup__sac__pixels__s1", "cartpole-swingup__sac__states__s1"};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  auto finished = [&] {
    for (const std::string& run : runs) {
      if (!fs::exists(out / run / "summary.json")) return false;
    }
    return capture("squeue -h").empty();
  };
  while (!finished() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::seconds(1));
  std::string task_logs;
  for (const auto& entry : fs::directory_iterator(out / "slurm" / "logs")) task_logs += slurp(entry.path());
  ASSERT_TRUE(finished()) << "the job did not finish in time\nsqueue: " << capture("squeue") << "\ntask logs:\n"
                          << task_logs << "\ndaemons:\n" << slurm.logs();
  EXPECT_NE(task_logs.find("array task 0, run cartpole-swingup__sac__pixels__s1"), std::string::npos) << task_logs;
  EXPECT_NE(task_logs.find("array task 1, run cartpole-swingup__sac__states__s1"), std::string::npos) << task_logs;

  const auto report = run_skipframe("report " + out.string() + " --at 200");
  ASSERT_EQ(report.exit_status, 0) << report.err;
  EXPECT_NE(report.out.find("sac (pixels)"), std::string::npos) << report.out;
  EXPECT_NE(report.out.find("sac (states)"), std::string::npos) << report.out;

  // Submitting again: every run has finished, so nothing is submitted.
  const auto again = run_skipframe("sweep --preset smoke --only task=cartpole-swingup --only method=sac --slurm --out " +
                                   out.string());
  ASSERT_EQ(again.exit_status, 0) << again.err;
  EXPECT_NE(again.out.find("nothing to submit"), std::string::npos) << again.out;
}

}  // namespace
}  // namespace skipframe
