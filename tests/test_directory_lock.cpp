// The directory lock (core/directory_lock) as a type: it refuses a held directory, frees it when it goes,
// and a lock that holds nothing (default or moved from) closes no descriptor of the process.
#include <fcntl.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>

#include "core/directory_lock.hpp"
#include "core/error.hpp"

using namespace shaker;

TEST_CASE("a directory lock refuses a second holder and closes only its own descriptor", "[lock]") {
  // Descriptor 0 open for the test, whatever the runner gave: a lock holding nothing must not close it.
  if (fcntl(0, F_GETFD) == -1) REQUIRE(open("/dev/null", O_RDONLY) == 0);
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("shaker_lock_" + std::to_string(getpid()))).string();
  std::filesystem::remove_all(dir);
  { DirectoryLock nothing; }
  CHECK(fcntl(0, F_GETFD) != -1);
  {
    DirectoryLock first(dir, "--out");
    CHECK_THROWS_AS(DirectoryLock(dir, "--out"), InputError);  // flock is per open file: refused here too
    DirectoryLock moved(std::move(first));
    CHECK_THROWS_AS(DirectoryLock(dir, "--out"), InputError);  // the move keeps it held
  }
  CHECK(fcntl(0, F_GETFD) != -1);              // the moved-from lock closed nothing
  CHECK_NOTHROW(DirectoryLock(dir, "--out"));  // free again once its holder went
  std::filesystem::remove_all(dir);
}
