// /proc "name: value" lines as /proc/cpuinfo (tab-padded names) and /proc/meminfo write them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/util/machine_description.h"
#include "core/util/proc_field.h"

namespace skipframe {
namespace {

std::string write_proc_like_file() {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "skipframe_proc_field_test.txt";
  std::ofstream(file) << "processor\t: 0\nmodel name\t: AMD EPYC 7B13\nflags\t\t: fpu avx2 fma\n"
                         "MemTotalX:   1 kB\nMemTotal:       24683532 kB\nEmpty:\n";
  return file.string();
}

TEST(ProcField, FindsTheLineByItsWholeNameAndTrimsTheValue) {
  const std::string file = write_proc_like_file();
  EXPECT_EQ(proc_field(file.c_str(), "model name"), "AMD EPYC 7B13");
  EXPECT_EQ(proc_field(file.c_str(), "flags"), "fpu avx2 fma");
  EXPECT_EQ(proc_field(file.c_str(), "MemTotal"), "24683532 kB");  // not MemTotalX's
  EXPECT_EQ(proc_field(file.c_str(), "Mem"), "");                  // no partial names
  EXPECT_EQ(proc_field(file.c_str(), "Empty"), "");
  EXPECT_EQ(proc_field(file.c_str(), "absent"), "");
  EXPECT_EQ(proc_field("/nonexistent/skipframe/file", "MemTotal"), "");
}

TEST(MachineDescription, NamesThreadsAndVectorUnitOnLinux) {
  if (!std::filesystem::exists("/proc/cpuinfo") || !std::filesystem::exists("/proc/meminfo")) {
    GTEST_SKIP() << "no /proc here (a chroot without it mounted): nothing to describe the machine from";
  }
  const std::string line = describe_machine();
  EXPECT_NE(line.find("hardware threads"), std::string::npos) << line;
  EXPECT_TRUE(line.find("AVX") != std::string::npos || line.find("no AVX2") != std::string::npos) << line;
  EXPECT_NE(line.find("GiB"), std::string::npos) << line;
}

}  // namespace
}  // namespace skipframe
