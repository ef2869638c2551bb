#include "core/util/text_file.h"

#include <fstream>
#include <sstream>

namespace skipframe {

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace skipframe
