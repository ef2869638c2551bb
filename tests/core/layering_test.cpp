// The layers hold: docs/architecture.md's library table, CMakeLists.txt's skipframe_layer() lines
// and the sources' #include lines say the same thing. Each folder's sources include only their
// own folder and the folders of the libraries it depends on (directly or through them), so
// nothing lower includes anything higher; and each library's project dependencies in CMake are
// the ones the table lists.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace skipframe {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = SKIPFRAME_SOURCE_DIR;

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Layer {
  std::string folder;
  std::set<std::string> depends;  // project libraries
};

// | `skipframe_x` | `folder/` | `skipframe_a`, `skipframe_b` | ... |
std::map<std::string, Layer> documented_layers() {
  std::map<std::string, Layer> layers;
  const std::regex row(R"(^\| `(skipframe_\w+)` \| `([\w/]+)/` \| ([^|]*)\|)");
  const std::regex library(R"(`(skipframe_\w+)`)");
  std::istringstream in(slurp(kSource / "docs" / "architecture.md"));
  for (std::string line; std::getline(in, line);) {
    std::smatch match;
    if (!std::regex_search(line, match, row)) continue;
    Layer layer;
    layer.folder = match[2];
    const std::string depends = match[3];
    for (auto it = std::sregex_iterator(depends.begin(), depends.end(), library); it != std::sregex_iterator(); ++it) {
      layer.depends.insert((*it)[1]);
    }
    layers[match[1]] = layer;
  }
  return layers;
}

// skipframe_layer(NAME FOLDER [REGISTERS] [TORCH] DEPENDS a b ...) as CMake is told.
std::map<std::string, Layer> cmake_layers() {
  std::map<std::string, Layer> layers;
  const std::string cmake = slurp(kSource / "CMakeLists.txt");
  const std::regex call(R"(\nskipframe_layer\((skipframe_\w+) ([\w/]+)([^)]*)\))");
  const std::regex library(R"(\b(skipframe_\w+)\b)");
  for (auto it = std::sregex_iterator(cmake.begin(), cmake.end(), call); it != std::sregex_iterator(); ++it) {
    Layer layer;
    layer.folder = (*it)[2];
    const std::string rest = (*it)[3];
    for (auto dep = std::sregex_iterator(rest.begin(), rest.end(), library); dep != std::sregex_iterator(); ++dep) {
      layer.depends.insert((*dep)[1]);
    }
    layers[(*it)[1]] = layer;
  }
  return layers;
}

TEST(Layering, TheDocumentedTableIsCMakes) {
  const auto documented = documented_layers();
  const auto cmake = cmake_layers();
  ASSERT_GE(cmake.size(), 10u) << "CMakeLists.txt's skipframe_layer() lines were not found";
  ASSERT_EQ(documented.size(), cmake.size()) << "docs/architecture.md's table lists another set of libraries";
  for (const auto& [name, layer] : cmake) {
    ASSERT_EQ(documented.count(name), 1u) << name << " is not in docs/architecture.md's table";
    EXPECT_EQ(documented.at(name).folder, layer.folder) << name;
    EXPECT_EQ(documented.at(name).depends, layer.depends) << name;
  }
}

TEST(Layering, NoFolderIncludesALayerAboveIt) {
  const auto layers = cmake_layers();
  std::map<std::string, std::string> library_of_folder;
  for (const auto& [name, layer] : layers) library_of_folder[layer.folder] = name;
  // Everything each library may reach: itself and its dependencies' closure.
  std::map<std::string, std::set<std::string>> reach;
  std::function<const std::set<std::string>&(const std::string&)> closure = [&](const std::string& name) -> const std::set<std::string>& {
    auto found = reach.find(name);
    if (found != reach.end()) return found->second;
    std::set<std::string> all = {name};
    for (const std::string& dep : layers.at(name).depends) {
      if (layers.count(dep) == 0) continue;
      const auto& below = closure(dep);
      all.insert(below.begin(), below.end());
    }
    return reach[name] = all;
  };
  const std::regex include(R"(#include "([\w/]+)/[\w.]+\")");
  int checked = 0;
  for (const auto& [folder, name] : library_of_folder) {
    const std::set<std::string>& allowed = closure(name);
    for (const auto& entry : fs::directory_iterator(kSource / folder)) {
      const std::string extension = entry.path().extension().string();
      if (extension != ".h" && extension != ".cpp") continue;
      const std::string text = slurp(entry.path());
      for (auto it = std::sregex_iterator(text.begin(), text.end(), include); it != std::sregex_iterator(); ++it) {
        const std::string included = (*it)[1];
        const auto owner = library_of_folder.find(included);
        ASSERT_NE(owner, library_of_folder.end()) << entry.path() << " includes from " << included << ", no library's folder";
        EXPECT_EQ(allowed.count(owner->second), 1u)
            << folder << "/" << entry.path().filename().string() << " (" << name << ") includes " << (*it)[0]
            << ", which belongs to " << owner->second << ", not a layer below it";
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 300);
}

}  // namespace
}  // namespace skipframe
