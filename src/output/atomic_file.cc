#include "src/output/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "src/output/output_error.h"

namespace hoverguard {

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw OutputError(tmp + ": cannot be opened for writing: " + std::strerror(errno));
    out << text;
    if (!out.flush()) {
      const int error = errno;  // the stream keeps no reason; errno holds the failed write's
      out.close();
      std::remove(tmp.c_str());
      throw OutputError(tmp + ": write failed: " + std::strerror(error));
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot be written (rename from " + tmp + " failed: " +
                      std::strerror(error) + ")");
  }
}

}  // namespace hoverguard
