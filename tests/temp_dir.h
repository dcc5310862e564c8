// A temporary folder of a test's own (docs/CONVENTIONS.md, Tests): made with mkdtemp under
// $TMPDIR (else testing::TempDir()), so that no two tests, processes or checkouts ever write the
// same path, and removed with everything in it when the object goes.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace tendril::testing_support {

class TempDir {
 public:
  explicit TempDir(const std::string& tag = "test") {
    const char* env = std::getenv("TMPDIR");
    std::string base = env && *env ? env : ::testing::TempDir();
    while (base.size() > 1 && base.back() == '/') base.pop_back();
    std::filesystem::create_directories(base);
    std::string tmpl = base + "/tendril-" + tag + "-XXXXXX";
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr) {
      ADD_FAILURE() << "mkdtemp " << tmpl << " failed";
      return;
    }
    path_ = buf.data();
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  // A file name inside the folder.
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace tendril::testing_support
