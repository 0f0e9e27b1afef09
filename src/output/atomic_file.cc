#include "src/output/atomic_file.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace hoverguard {

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error(tmp + ": cannot be opened for writing");
    out << text;
    if (!out.flush()) {
      out.close();
      std::remove(tmp.c_str());
      throw std::runtime_error(tmp + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot be written (rename from " + tmp + " failed)");
  }
}

}  // namespace hoverguard
