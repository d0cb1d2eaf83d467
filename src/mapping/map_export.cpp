#include "active_object_search/mapping/map_export.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace aos {
namespace mapping {

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

void writePgm(const std::string& path, const slam::TernaryMap& map) {
  std::ostringstream s;
  s << "P5\n# CREATOR: active_object_search mapping " << map.resolution << " m/pix\n"
    << map.width << " " << map.height << "\n255\n";
  std::string body(static_cast<std::size_t>(map.width) * map.height, '\0');
  for (int r = 0; r < map.height; ++r) {
    const int row = map.height - 1 - r;  // image row 0 = the map's top row
    for (int c = 0; c < map.width; ++c) {
      const std::int8_t v = map.data[static_cast<std::size_t>(row) * map.width + c];
      const unsigned char px = v == 100 ? 0 : (v == 0 ? 254 : 205);
      body[static_cast<std::size_t>(r) * map.width + c] = static_cast<char>(px);
    }
  }
  writeFileAtomic(path, s.str() + body);
}

void writeMapYaml(const std::string& path, const std::string& image, const slam::TernaryMap& map) {
  std::ostringstream s;
  s.precision(10);
  s << "image: " << image << "\nresolution: " << map.resolution << "\norigin: [" << map.origin_x
    << ", " << map.origin_y << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  writeFileAtomic(path, s.str());
}

std::string npyHeader(const std::string& descr, const std::vector<std::size_t>& shape) {
  std::ostringstream d;
  d << "{'descr': '" << descr << "', 'fortran_order': False, 'shape': (";
  for (std::size_t i = 0; i < shape.size(); ++i) d << (i ? ", " : "") << shape[i];
  d << (shape.size() == 1 ? ",), }" : "), }");
  std::string dict = d.str();
  // magic (6) + version (2) + length (2) + dict + padding + '\n' is a multiple of 64
  const std::size_t total = 10 + dict.size() + 1;
  dict += std::string((64 - total % 64) % 64, ' ');
  dict += '\n';
  std::string h("\x93NUMPY\x01\x00", 8);
  h += static_cast<char>(dict.size() & 0xff);
  h += static_cast<char>((dict.size() >> 8) & 0xff);
  return h + dict;
}

namespace {
template <typename T>
void writeNpyT(const std::string& path, const std::vector<T>& data,
               const std::vector<std::size_t>& shape, const std::string& descr) {
  std::size_t n = 1;
  for (std::size_t s : shape) n *= s;
  if (n != data.size())
    throw std::invalid_argument("writeNpy " + path + ": " + std::to_string(data.size()) +
                                " values for a shape of " + std::to_string(n));
  std::string body(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T));
  writeFileAtomic(path, npyHeader(descr, shape) + body);  // x86 / ARM: little endian
}
}  // namespace

void writeNpy(const std::string& path, const std::vector<float>& data,
              const std::vector<std::size_t>& shape) {
  writeNpyT(path, data, shape, "<f4");
}
void writeNpy(const std::string& path, const std::vector<std::uint8_t>& data,
              const std::vector<std::size_t>& shape) {
  writeNpyT(path, data, shape, "|u1");
}

}  // namespace mapping
}  // namespace aos
