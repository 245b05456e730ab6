// The run folder lock and the refusal of a folder holding an earlier run (launch/run_folder.h),
// and the removal of zombie shared-memory files (launch/shm_cleanup.h) on a scratch directory.
#include "launch/run_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/config/config_node.h"
#include "tests/launch/config_error_of.h"
#include "launch/shm_cleanup.h"

namespace hpp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path Scratch(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("hpp_run_folder_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void Touch(const fs::path& p) { std::ofstream(p) << "x\n"; }


TEST(RunFolder, AFolderInUseIsRefusedUntilItsOwnerEnds) {
  const fs::path dir = Scratch("lock");
  {
    RunFolder first(dir.string(), RunFolder::Earlier::kRefuse);
    const std::string err = ConfigErrorOf([&] { RunFolder second(dir.string(), RunFolder::Earlier::kRemove); });
    EXPECT_THAT(err, HasSubstr("in use by another hpp_launch (pid " + std::to_string(::getpid()) + ")"));
  }
  EXPECT_EQ(ConfigErrorOf([&] { RunFolder again(dir.string(), RunFolder::Earlier::kRefuse); }), "");
}

TEST(RunFolder, AnEarlierRunIsRefusedOrRemovedButOtherFilesStay) {
  const fs::path dir = Scratch("earlier");
  Touch(dir / "summary.json");
  fs::create_directories(dir / "record");
  Touch(dir / "record" / "grid_frequency.csv");
  Touch(dir / "notes.txt");  // the user's own
  const std::string err = ConfigErrorOf([&] { RunFolder f(dir.string(), RunFolder::Earlier::kRefuse); });
  EXPECT_THAT(err, HasSubstr("holds an earlier run (summary.json, record)"));
  EXPECT_THAT(err, HasSubstr("--overwrite"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));  // refusing touches nothing

  EXPECT_EQ(ConfigErrorOf([&] { RunFolder f(dir.string(), RunFolder::Earlier::kKeep); }), "");
  EXPECT_TRUE(fs::exists(dir / "record" / "grid_frequency.csv"));

  EXPECT_EQ(ConfigErrorOf([&] { RunFolder f(dir.string(), RunFolder::Earlier::kRemove); }), "");
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "record"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
}

TEST(ShmCleanup, RemovesOnlyUnlockedOldSegmentsAndPorts) {
  const fs::path dir = Scratch("shm");
  const auto old = fs::file_time_type::clock::now() - std::chrono::minutes(5);
  for (const char* f : {"fastrtps_0123456789abcdef", "fastrtps_0123456789abcdef_el",   // zombie segment
                        "fastrtps_fedcba9876543210", "fastrtps_fedcba9876543210_el",   // live segment
                        "fastrtps_port7411", "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex",  // zombie port
                        "fastrtps_1111222233334444", "fastrtps_1111222233334444_el",   // fresh: too young
                        "fastrtps_port7660", "sem.fastrtps_port7660_mutex",  // own domain, lock file gone
                        "fastrtps_port9999", "sem.fastrtps_port9999_mutex",  // another domain's
                        "unrelated_el"}) {
    Touch(dir / f);
    if (std::string(f).find("1111") == std::string::npos) fs::last_write_time(dir / f, old);
  }
  // A live owner holds its lock through an open file description of its own.
  const int fd = ::open((dir / "fastrtps_fedcba9876543210_el").c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);

  const ShmCleanupResult r = RemoveZombieShmFiles(dir.string(), std::chrono::seconds(10), DomainPortRange(1));
  ::close(fd);
  EXPECT_EQ(r.segments, 1);
  EXPECT_EQ(r.ports, 2);
  EXPECT_EQ(r.in_use, 1);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_0123456789abcdef"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_0123456789abcdef_el"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7411"));
  EXPECT_FALSE(fs::exists(dir / "sem.fastrtps_port7411_mutex"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_fedcba9876543210"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_1111222233334444"));
  EXPECT_TRUE(fs::exists(dir / "unrelated_el"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7660"));
  EXPECT_FALSE(fs::exists(dir / "sem.fastrtps_port7660_mutex"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port9999"));
  EXPECT_EQ(DomainPortRange(1), std::make_pair(7650, 7899));
}

// A run of 125 participants on domain 1: ids 120..124 listen on 7900..7909, the numbers of
// domain 2. Their port files, left without a lock file, are the run's own; a young one there may
// be a domain-2 participant being created, and one past the run's range is another run's.
TEST(ShmCleanup, RemovesTheLocklessPortsOfALargeRunThatSpillIntoTheNextDomain) {
  EXPECT_EQ(RunPortRange(1, 10), DomainPortRange(1));
  EXPECT_EQ(RunPortRange(1, 125), std::make_pair(7650, 7909));
  const fs::path dir = Scratch("shm_spill");
  const auto old = fs::file_time_type::clock::now() - std::chrono::minutes(5);
  for (const char* f : {"fastrtps_port7900", "sem.fastrtps_port7900_mutex",    // spilled, old: the run's
                        "fastrtps_port7908", "sem.fastrtps_port7908_mutex",    // spilled, old: the run's
                        "fastrtps_port7906", "sem.fastrtps_port7906_mutex",    // spilled, young: kept
                        "fastrtps_port7912", "sem.fastrtps_port7912_mutex"}) {  // past the range: kept
    Touch(dir / f);
    if (std::string(f).find("7906") == std::string::npos) fs::last_write_time(dir / f, old);
  }
  const ShmCleanupResult r = RemoveZombieShmFiles(dir.string(), std::chrono::seconds(10), RunPortRange(1, 125));
  EXPECT_EQ(r.ports, 2);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7900"));
  EXPECT_FALSE(fs::exists(dir / "sem.fastrtps_port7900_mutex"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7908"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port7906"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port7912"));
  EXPECT_TRUE(fs::exists(dir / "sem.fastrtps_port7912_mutex"));
}

}  // namespace
}  // namespace hpp
