#include "active_object_search/hybrid_map/map_io.h"

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

namespace aos {
namespace hybrid_map {

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

namespace {

constexpr const char* kFormat = "aos_hybrid_map_topology";
constexpr int kVersion = 1;

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string pose(const slam::Pose2& p) {
  return "[" + number(p.x) + ", " + number(p.y) + ", " + number(p.theta) + "]";
}

// A strict reader of the layout serializeTopology writes.
class Reader {
 public:
  Reader(const std::string& name, int line, const std::string& text)
      : name_(name), line_(line), s_(text) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw MapFormatError(name_ + " line " + std::to_string(line_) + ": " + what);
  }
  void expect(const std::string& lit) {
    if (s_.compare(pos_, lit.size(), lit) != 0)
      fail("expected '" + lit + "' at column " + std::to_string(pos_ + 1));
    pos_ += lit.size();
  }
  double real() {
    const char* start = s_.c_str() + pos_;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(start, &end);
    if (end == start || errno == ERANGE || !std::isfinite(v))
      fail("expected a finite number at column " + std::to_string(pos_ + 1));
    pos_ += static_cast<std::size_t>(end - start);
    return v;
  }
  int integer() {
    const double v = real();
    if (v != static_cast<double>(static_cast<int>(v)) || v < -1e9 || v > 1e9)
      fail("expected an integer");
    return static_cast<int>(v);
  }
  bool boolean() {
    if (s_.compare(pos_, 4, "true") == 0) { pos_ += 4; return true; }
    if (s_.compare(pos_, 5, "false") == 0) { pos_ += 5; return false; }
    fail("expected true or false at column " + std::to_string(pos_ + 1));
  }
  slam::Pose2 pose2() {
    slam::Pose2 p;
    expect("[");
    p.x = real();
    expect(", ");
    p.y = real();
    expect(", ");
    p.theta = real();
    expect("]");
    return p;
  }
  std::vector<int> intList() {
    std::vector<int> v;
    expect("[");
    if (s_.compare(pos_, 1, "]") == 0) { ++pos_; return v; }
    for (;;) {
      v.push_back(integer());
      if (s_.compare(pos_, 1, "]") == 0) { ++pos_; return v; }
      expect(", ");
    }
  }
  void end() {
    if (pos_ != s_.size()) fail("unexpected text at column " + std::to_string(pos_ + 1));
  }

 private:
  std::string name_;
  int line_;
  const std::string& s_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string serializeTopology(const TopologicalMap& map) {
  std::ostringstream s;
  s << "# Topology of the hybrid map (active_object_search, docs/hybrid_map.md).\n";
  s << "format: " << kFormat << "\n";
  s << "version: " << kVersion << "\n";
  s << "current_room: " << map.currentRoom() << "\n";
  s << "rooms:\n";
  for (const Room& r : map.rooms()) {
    s << "  - {id: " << r.id << ", visited: " << (r.visited ? "true" : "false")
      << ", explored: " << (r.explored ? "true" : "false") << ", doorways: [";
    for (std::size_t i = 0; i < r.doorways.size(); ++i) s << (i ? ", " : "") << r.doorways[i];
    s << "]}\n";
  }
  s << "doorways:" << (map.doorways().empty() ? " []" : "") << "\n";
  for (const Doorway& d : map.doorways())
    s << "  - {id: " << d.id << ", room1: " << d.room1 << ", room2: " << d.room2
      << ", pose1: " << pose(d.pose1) << ", pose2: " << pose(d.pose2) << "}\n";
  const std::string body = s.str();
  char sum[64];
  std::snprintf(sum, sizeof(sum), "checksum: \"fnv1a64:%016" PRIx64 "\"\n", fnv1a64(body));
  return body + sum;
}

TopologicalMap parseTopology(const std::string& text, const std::string& name,
                             const TopologyOptions& options) {
  // Split into lines; the last must be the checksum of everything before it.
  std::vector<std::string> lines;
  std::vector<std::size_t> starts;
  std::size_t p = 0;
  while (p < text.size()) {
    const std::size_t e = text.find('\n', p);
    if (e == std::string::npos)
      throw MapFormatError(name + ": ends without a newline (partial file?)");
    starts.push_back(p);
    lines.push_back(text.substr(p, e - p));
    p = e + 1;
  }
  if (lines.empty()) throw MapFormatError(name + ": empty file");
  const int last = static_cast<int>(lines.size());
  {
    Reader r(name, last, lines.back());
    r.expect("checksum: \"fnv1a64:");
    const std::string& l = lines.back();
    if (l.size() != 19 + 16 + 1)
      throw MapFormatError(name + " line " + std::to_string(last) +
                           ": no checksum line at the end (partial file?)");
    const std::string hex = l.substr(19, 16);
    char want[17];
    std::snprintf(want, sizeof(want), "%016" PRIx64, fnv1a64(text.substr(0, starts.back())));
    if (hex != want || l.back() != '"')
      throw MapFormatError(name + ": checksum mismatch (file modified or corrupt)");
  }
  std::size_t i = 0;
  auto next = [&]() -> std::pair<int, const std::string*> {
    while (i + 1 < lines.size() && (lines[i].empty() || lines[i][0] == '#')) ++i;
    if (i + 1 >= lines.size())
      throw MapFormatError(name + ": unexpected end of document");
    const int lineno = static_cast<int>(i) + 1;
    return {lineno, &lines[i++]};
  };
  auto header = next();
  Reader(name, header.first, *header.second).expect(std::string("format: ") + kFormat);
  auto version = next();
  {
    Reader r(name, version.first, *version.second);
    r.expect("version: ");
    const int v = r.integer();
    r.end();
    if (v != kVersion) r.fail("version " + std::to_string(v) + ", this build reads " +
                              std::to_string(kVersion));
  }
  auto cur = next();
  Reader rc(name, cur.first, *cur.second);
  rc.expect("current_room: ");
  const int current = rc.integer();
  rc.end();
  auto rooms_header = next();
  Reader(name, rooms_header.first, *rooms_header.second).expect("rooms:");
  std::vector<Room> rooms;
  std::vector<Doorway> doorways;
  for (;;) {
    auto l = next();
    if (*l.second == "doorways:" || *l.second == "doorways: []") {
      if (*l.second == "doorways: []") break;
      while (i + 1 < lines.size()) {
        auto d = next();
        Reader r(name, d.first, *d.second);
        Doorway dw;
        r.expect("  - {id: ");
        dw.id = r.integer();
        r.expect(", room1: ");
        dw.room1 = r.integer();
        r.expect(", room2: ");
        dw.room2 = r.integer();
        r.expect(", pose1: ");
        dw.pose1 = r.pose2();
        r.expect(", pose2: ");
        dw.pose2 = r.pose2();
        r.expect("}");
        r.end();
        doorways.push_back(dw);
      }
      break;
    }
    Reader r(name, l.first, *l.second);
    Room room;
    r.expect("  - {id: ");
    room.id = r.integer();
    r.expect(", visited: ");
    room.visited = r.boolean();
    r.expect(", explored: ");
    room.explored = r.boolean();
    r.expect(", doorways: ");
    room.doorways = r.intList();
    r.expect("}");
    r.end();
    rooms.push_back(room);
  }
  try {
    return TopologicalMap::fromParts(std::move(rooms), std::move(doorways), current, options);
  } catch (const std::invalid_argument& e) {
    throw MapFormatError(name + ": " + e.what());
  }
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  std::size_t done = 0;
  bool ok = true;
  std::string why;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      ok = false;
      why = std::strerror(errno);
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (ok && ::fsync(fd) != 0) {
    ok = false;
    why = std::strerror(errno);
  }
  if (::close(fd) != 0 && ok) {
    ok = false;
    why = std::strerror(errno);
  }
  if (ok && ::rename(tmp.c_str(), path.c_str()) != 0) {
    ok = false;
    why = std::strerror(errno);
  }
  if (!ok) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + why + " (previous file kept)");
  }
}

void saveTopology(const TopologicalMap& map, const std::string& path) {
  writeFileAtomically(path, serializeTopology(map));
}

TopologicalMap loadTopology(const std::string& path, const TopologyOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapFormatError(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return parseTopology(s.str(), path, options);
}

}  // namespace hybrid_map
}  // namespace aos
