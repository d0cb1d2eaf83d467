// Save and restore of the hybrid map: formats and the atomic directory swap (map_store.h,
// docs/hybrid_map.md "Save and restore").
#include "active_object_search/hybrid_mapper/map_store.h"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <tuple>

#include <fcntl.h>
#include <unistd.h>

#include "active_object_search/mapping/map_export.h"

namespace aos {
namespace hybrid_mapper {
namespace fs = std::filesystem;
using hybrid_map::fnv1a64;

namespace {

constexpr char kMagic[8] = {'A', 'O', 'S', 'H', 'M', 'A', 'P', '\0'};
constexpr std::uint32_t kContainerVersion = 1;
constexpr const char* kManifestFormat = "aos_hybrid_map_directory";
constexpr int kManifestVersion = 1;

std::string hex64(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016" PRIx64, v);
  return b;
}

// little-endian writer / reader of fixed-size values
class Out {
 public:
  template <typename T>
  void put(T v) {
    static_assert(std::is_arithmetic<T>::value, "numbers only");
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    s_.append(b, sizeof(T));  // the build targets are little endian (x86-64, aarch64)
  }
  void bytes(const std::string& b) { s_ += b; }
  void pose(const slam::Pose2& p) {
    put<double>(p.x);
    put<double>(p.y);
    put<double>(p.theta);
  }
  const std::string& str() const { return s_; }

 private:
  std::string s_;
};

class In {
 public:
  In(const std::string& s, const std::string& name) : s_(s), name_(name) {}
  template <typename T>
  T get(const char* what) {
    if (s_.size() - pos_ < sizeof(T))
      throw MapFormatError(name_ + ": truncated (" + what + " at byte " + std::to_string(pos_) + ")");
    T v;
    std::memcpy(&v, s_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  double real(const char* what) {
    const double v = get<double>(what);
    if (!std::isfinite(v)) fail(std::string(what) + " is not finite");
    return v;
  }
  slam::Pose2 pose(const char* what) {
    slam::Pose2 p;
    p.x = real(what);
    p.y = real(what);
    p.theta = real(what);
    return p;
  }
  std::uint32_t count(const char* what, std::size_t bytes_each) {
    const std::uint32_t n = get<std::uint32_t>(what);
    if (bytes_each > 0 && static_cast<std::uint64_t>(n) * bytes_each > s_.size() - pos_)
      fail(std::string("truncated: ") + std::to_string(n) + " " + what + " announced");
    return n;
  }
  void end() const {
    if (pos_ != s_.size())
      fail(std::to_string(s_.size() - pos_) + " bytes after the last entry");
  }
  [[noreturn]] void fail(const std::string& what) const { throw MapFormatError(name_ + ": " + what); }

 private:
  const std::string& s_;
  std::string name_;
  std::size_t pos_ = 0;
};

std::string readFile(const std::string& path, const std::string& name) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw MapFormatError(name + ": missing or unreadable");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw MapFormatError(name + ": read error");
  return ss.str();
}

// writes and fsyncs one file (inside the temporary directory: no rename needed)
void writeSynced(const std::string& path, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      throw std::runtime_error("cannot write " + path + ": " + std::strerror(e));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error("cannot fsync " + path + ": " + std::strerror(e));
  }
  if (::close(fd) != 0) throw std::runtime_error("cannot close " + path + ": " + std::strerror(errno));
}

void syncPath(const std::string& path) {  // a file written by others, or a directory
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  const int r = ::fsync(fd);
  const int e = errno;
  ::close(fd);
  if (r != 0 && e != EINVAL) throw std::runtime_error("cannot fsync " + path + ": " + std::strerror(e));
}

std::string roomDirName(int room) { return "room_" + std::to_string(room); }

// ---- manifest -------------------------------------------------------------------------------
struct ManifestEntry {
  std::string path;
  std::uint64_t bytes = 0;
  std::uint64_t checksum = 0;
};

std::string serializeManifest(const std::vector<ManifestEntry>& files) {
  std::string s =
      "# Hybrid map directory of active_object_search (docs/hybrid_map.md \"Save and restore\").\n"
      "format: " + std::string(kManifestFormat) + "\nversion: " + std::to_string(kManifestVersion) +
      "\nfiles:\n";
  for (const ManifestEntry& e : files)
    s += "  - {path: " + e.path + ", bytes: " + std::to_string(e.bytes) + ", fnv1a64: " +
         hex64(e.checksum) + "}\n";
  s += "checksum: \"fnv1a64:" + hex64(fnv1a64(s)) + "\"\n";
  return s;
}

std::vector<ManifestEntry> parseManifest(const std::string& text, const std::string& name) {
  // the checksum line covers every byte before it
  const std::string key = "checksum: \"fnv1a64:";
  const std::size_t at = text.rfind(key);
  if (at == std::string::npos || (at > 0 && text[at - 1] != '\n'))
    throw MapFormatError(name + ": no checksum line (a partial file)");
  const std::string tail = text.substr(at + key.size());
  if (tail.size() != 16 + 2 || tail.compare(16, 2, "\"\n") != 0)
    throw MapFormatError(name + ": malformed checksum line");
  if (tail.substr(0, 16) != hex64(fnv1a64(text.substr(0, at))))
    throw MapFormatError(name + ": checksum mismatch (the file was modified or is corrupt)");
  std::istringstream in(text.substr(0, at));
  std::string line;
  int lineno = 0;
  auto fail = [&](const std::string& what) -> void {
    throw MapFormatError(name + " line " + std::to_string(lineno) + ": " + what);
  };
  std::vector<ManifestEntry> out;
  bool format = false, version = false, files = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    if (line == std::string("format: ") + kManifestFormat) { format = true; continue; }
    if (line.rfind("format: ", 0) == 0) fail("not a hybrid map directory manifest: " + line);
    if (line.rfind("version: ", 0) == 0) {
      if (line != "version: " + std::to_string(kManifestVersion)) fail("unsupported " + line);
      version = true;
      continue;
    }
    if (line == "files:") { files = true; continue; }
    char path[256];
    unsigned long long bytes = 0;
    char sum[17];
    int used = 0;
    if (!files || std::sscanf(line.c_str(), "  - {path: %255[^,], bytes: %llu, fnv1a64: %16[0-9a-f]}%n",
                              path, &bytes, sum, &used) != 3 ||
        used != static_cast<int>(line.size()) || std::strlen(sum) != 16)
      fail("unexpected line '" + line + "'");
    ManifestEntry e;
    e.path = path;
    if (e.path.empty() || e.path[0] == '/' || e.path.find("..") != std::string::npos)
      fail("file path '" + e.path + "' outside the directory");
    e.bytes = bytes;
    e.checksum = std::strtoull(sum, nullptr, 16);
    out.push_back(e);
  }
  if (!format || !version || !files) throw MapFormatError(name + ": format, version or files missing");
  return out;
}

}  // namespace

// ---- container ------------------------------------------------------------------------------
std::string encodeContainer(const std::string& kind, const std::string& payload) {
  Out o;
  o.bytes(std::string(kMagic, sizeof kMagic));
  o.put<std::uint32_t>(kContainerVersion);
  o.put<std::uint32_t>(static_cast<std::uint32_t>(kind.size()));
  o.bytes(kind);
  o.put<std::uint64_t>(payload.size());
  o.bytes(payload);
  o.put<std::uint64_t>(fnv1a64(o.str()));
  return o.str();
}

std::string decodeContainer(const std::string& bytes, const std::string& kind,
                            const std::string& name) {
  if (bytes.size() < sizeof kMagic || bytes.compare(0, sizeof kMagic, kMagic, sizeof kMagic) != 0)
    throw MapFormatError(name + ": not a hybrid map file (wrong magic; truncated or another format)");
  In in(bytes, name);
  in.get<std::uint64_t>("magic");
  const std::uint32_t version = in.get<std::uint32_t>("version");
  if (version != kContainerVersion)
    in.fail("unsupported version " + std::to_string(version));
  const std::uint32_t kind_size = in.count("kind bytes", 1);
  std::string k;
  for (std::uint32_t i = 0; i < kind_size; ++i) k += in.get<char>("kind");
  if (k != kind) in.fail("holds '" + k + "', expected '" + kind + "'");
  const std::uint64_t n = in.get<std::uint64_t>("payload size");
  const std::size_t start = sizeof kMagic + 8 + kind_size + 8;
  if (bytes.size() < start || n > bytes.size() - start || bytes.size() - start - n < 8)
    in.fail("truncated: " + std::to_string(bytes.size()) + " bytes, the header announces " +
            std::to_string(start + n + 8));
  if (bytes.size() - start - n > 8)
    in.fail(std::to_string(bytes.size() - start - n - 8) + " bytes after the checksum");
  std::uint64_t sum;
  std::memcpy(&sum, bytes.data() + start + n, 8);
  if (sum != fnv1a64(bytes.substr(0, start + n)))
    in.fail("checksum mismatch (the file was modified or is corrupt)");
  return bytes.substr(start, n);
}

// ---- SLAM grid: the allocated tiles, every cell (hits, visits, mean hit offsets) ---------
std::string serializeSlamGrid(const slam::TiledGrid& grid) {
  Out o;
  o.put<double>(grid.resolution());
  std::vector<std::pair<int, int>> tiles;
  slam::CellIndex lo, hi;
  const int T = slam::TiledGrid::kTileSize;
  if (grid.bounds(&lo, &hi))
    for (int ty = lo.y / T - 1; ty <= hi.y / T + 1; ++ty)
      for (int tx = lo.x / T - 1; tx <= hi.x / T + 1; ++tx)
        if (grid.cell(tx * T, ty * T) != nullptr) tiles.emplace_back(tx, ty);
  o.put<std::uint32_t>(static_cast<std::uint32_t>(tiles.size()));
  for (const auto& [tx, ty] : tiles) {
    o.put<std::int32_t>(tx);
    o.put<std::int32_t>(ty);
    for (int y = 0; y < T; ++y)
      for (int x = 0; x < T; ++x) {
        const slam::Cell& c = *grid.cell(tx * T + x, ty * T + y);
        o.put<float>(c.sum_dx);
        o.put<float>(c.sum_dy);
        o.put<std::int32_t>(c.hits);
        o.put<std::int32_t>(c.visits);
      }
  }
  return encodeContainer("slam_grid", o.str());
}

slam::TiledGrid parseSlamGrid(const std::string& bytes, const std::string& name,
                              double expected_resolution) {
  const std::string payload = decodeContainer(bytes, "slam_grid", name);
  In in(payload, name);
  const double res = in.real("resolution");
  if (std::fabs(res - expected_resolution) > 1e-12)
    in.fail("resolution " + std::to_string(res) + " differs from the SLAM's delta " +
            std::to_string(expected_resolution));
  const int T = slam::TiledGrid::kTileSize;
  slam::TiledGrid grid(res);
  const std::uint32_t n = in.count("tiles", 8 + static_cast<std::size_t>(T) * T * 16);
  for (std::uint32_t i = 0; i < n; ++i) {
    const int tx = in.get<std::int32_t>("tile x"), ty = in.get<std::int32_t>("tile y");
    if (std::abs(tx) > (1 << 20) || std::abs(ty) > (1 << 20)) in.fail("tile index out of range");
    if (grid.cell(tx * T, ty * T) != nullptr) in.fail("tile (" + std::to_string(tx) + ", " +
                                                      std::to_string(ty) + ") twice");
    for (int y = 0; y < T; ++y)
      for (int x = 0; x < T; ++x) {
        slam::Cell c;
        c.sum_dx = in.get<float>("cell");
        c.sum_dy = in.get<float>("cell");
        c.hits = in.get<std::int32_t>("cell");
        c.visits = in.get<std::int32_t>("cell");
        if (c.hits < 0 || c.visits < 0 || !std::isfinite(c.sum_dx) || !std::isfinite(c.sum_dy))
          in.fail("bad cell in tile (" + std::to_string(tx) + ", " + std::to_string(ty) + ")");
        grid.mutableCell(tx * T + x, ty * T + y) = c;
      }
  }
  in.end();
  return grid;
}

// ---- Object-Maps: the touched cells of every class -----------------------------------------
std::string serializeObjectMaps(const mapping::ObjectMapper& maps) {
  Out o;
  o.put<double>(maps.options().resolution);
  o.put<double>(maps.options().prior);
  o.put<std::uint32_t>(mapping::kObjectClasses);
  for (int c = 0; c < mapping::kObjectClasses; ++c) {
    std::vector<std::tuple<int, int, int, float>> cells;
    maps.map(c).forEach([&](const mapping::VoxelKey& k, double v) {
      cells.emplace_back(k.z, k.y, k.x, static_cast<float>(v));
    });
    std::sort(cells.begin(), cells.end());
    o.put<std::uint32_t>(static_cast<std::uint32_t>(cells.size()));
    for (const auto& [z, y, x, v] : cells) {
      o.put<std::int32_t>(x);
      o.put<std::int32_t>(y);
      o.put<std::int32_t>(z);
      o.put<float>(v);
    }
  }
  return encodeContainer("object_maps", o.str());
}

void parseObjectMaps(const std::string& bytes, const std::string& name, mapping::ObjectMapper* maps) {
  const std::string payload = decodeContainer(bytes, "object_maps", name);
  In in(payload, name);
  const double res = in.real("resolution"), prior = in.real("prior");
  if (std::fabs(res - maps->options().resolution) > 1e-12 || std::fabs(prior - maps->options().prior) > 1e-12)
    in.fail("resolution " + std::to_string(res) + " / prior " + std::to_string(prior) +
            " differ from the mapping options' " + std::to_string(maps->options().resolution) +
            " / " + std::to_string(maps->options().prior));
  const std::uint32_t classes = in.get<std::uint32_t>("classes");
  if (classes != static_cast<std::uint32_t>(mapping::kObjectClasses))
    in.fail(std::to_string(classes) + " classes, expected " + std::to_string(mapping::kObjectClasses));
  for (int c = 0; c < mapping::kObjectClasses; ++c) {
    const std::uint32_t n = in.count("cells", 16);
    for (std::uint32_t i = 0; i < n; ++i) {
      mapping::VoxelKey k;
      k.x = in.get<std::int32_t>("cell");
      k.y = in.get<std::int32_t>("cell");
      k.z = in.get<std::int32_t>("cell");
      const float v = in.get<float>("cell");
      if (!(v >= 0.0f && v <= 1.0f))
        in.fail("class " + std::to_string(c) + ": probability " + std::to_string(v) + " outside [0, 1]");
      if (std::abs(k.x) >= (1 << 22) || std::abs(k.y) >= (1 << 22) || std::abs(k.z) >= (1 << 22))
        in.fail("class " + std::to_string(c) + ": voxel index out of range");
      maps->set(c, k, v);
    }
  }
  in.end();
}

// ---- Room-Type-Map: the cells the camera updated --------------------------------------------
std::string serializeRoomTypes(const mapping::RoomTypeMapper& map) {
  Out o;
  o.put<double>(map.resolution());
  o.put<std::uint32_t>(mapping::kRoomTypes);
  std::vector<std::pair<int, int>> cells;
  int x0, y0, x1, y1;
  if (map.bounds(&x0, &y0, &x1, &y1))
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (map.seenCount(x, y) > 0) cells.emplace_back(x, y);
  o.put<std::uint32_t>(static_cast<std::uint32_t>(cells.size()));
  for (const auto& [x, y] : cells) {
    o.put<std::int32_t>(x);
    o.put<std::int32_t>(y);
    o.put<std::uint16_t>(static_cast<std::uint16_t>(map.seenCount(x, y)));
    for (float p : map.distribution(x, y)) o.put<float>(p);
  }
  return encodeContainer("room_types", o.str());
}

void parseRoomTypes(const std::string& bytes, const std::string& name, mapping::RoomTypeMapper* map) {
  const std::string payload = decodeContainer(bytes, "room_types", name);
  In in(payload, name);
  const double res = in.real("resolution");
  if (std::fabs(res - map->resolution()) > 1e-12)
    in.fail("resolution " + std::to_string(res) + " differs from the mapping options' " +
            std::to_string(map->resolution()));
  const std::uint32_t types = in.get<std::uint32_t>("room types");
  if (types != static_cast<std::uint32_t>(mapping::kRoomTypes))
    in.fail(std::to_string(types) + " room types, expected " + std::to_string(mapping::kRoomTypes));
  const std::uint32_t n = in.count("cells", 10 + 4 * mapping::kRoomTypes);
  std::vector<float> p(mapping::kRoomTypes);
  for (std::uint32_t i = 0; i < n; ++i) {
    const int x = in.get<std::int32_t>("cell"), y = in.get<std::int32_t>("cell");
    const int seen = in.get<std::uint16_t>("cell");
    for (float& v : p) {
      v = in.get<float>("cell");
      if (!(v >= 0.0f && v <= 1.0f))
        in.fail("cell (" + std::to_string(x) + ", " + std::to_string(y) + "): probability outside [0, 1]");
    }
    if (seen < 1) in.fail("cell (" + std::to_string(x) + ", " + std::to_string(y) + ") never seen");
    map->setCell(x, y, p.data(), seen);
  }
  in.end();
}

// ---- OctoMap --------------------------------------------------------------------------------
std::string serializeOctree(const octomap::OcTree& tree) {
  std::ostringstream s(std::ios::binary);
  if (!tree.write(s)) throw std::runtime_error("liboctomap could not write the OctoMap");
  return s.str();
}

std::shared_ptr<octomap::OcTree> parseOctree(const std::string& bytes, const std::string& name) {
  if (bytes.compare(0, 21, "# Octomap OcTree file") != 0)
    throw MapFormatError(name + ": not a liboctomap .ot file");
  std::istringstream s(bytes, std::ios::binary);
  std::unique_ptr<octomap::AbstractOcTree> t(octomap::AbstractOcTree::read(s));
  auto* tree = dynamic_cast<octomap::OcTree*>(t.get());
  if (tree == nullptr) throw MapFormatError(name + ": liboctomap could not read an OcTree from it");
  if (s.peek() != std::char_traits<char>::eof() || s.bad())
    throw MapFormatError(name + ": bytes after the tree");
  t.release();
  return std::shared_ptr<octomap::OcTree>(tree);
}

// ---- room state -----------------------------------------------------------------------------
std::string serializeRoomState(const RoomState& st) {
  Out o;
  o.put<std::int32_t>(st.room_id);
  o.pose(st.pose);
  o.pose(st.odometry);
  o.put<double>(st.stamp);
  o.put<std::int32_t>(st.doorway_next_id);
  o.put<std::uint32_t>(static_cast<std::uint32_t>(st.doorways.size()));
  for (const mapping::Doorway& d : st.doorways) {
    o.put<std::int32_t>(d.id);
    o.pose(d.pose);
    o.put<std::uint32_t>(static_cast<std::uint32_t>(d.pose_array.size()));
    for (const slam::Pose2& p : d.pose_array) o.pose(p);
    o.put<std::uint32_t>(static_cast<std::uint32_t>(d.oldest));
    o.put<std::int32_t>(d.counterpart_id);
    o.put<std::int32_t>(d.this_room);
    o.put<std::int32_t>(d.other_room);
    o.put<std::int32_t>(d.detections);
  }
  return encodeContainer("room_state", o.str());
}

RoomState parseRoomState(const std::string& bytes, const std::string& name) {
  const std::string payload = decodeContainer(bytes, "room_state", name);
  In in(payload, name);
  RoomState st;
  st.room_id = in.get<std::int32_t>("room id");
  st.pose = in.pose("pose");
  st.odometry = in.pose("odometry");
  st.stamp = in.real("stamp");
  st.doorway_next_id = in.get<std::int32_t>("next doorway id");
  const std::uint32_t n = in.count("doorways", 44);
  for (std::uint32_t i = 0; i < n; ++i) {
    mapping::Doorway d;
    d.id = in.get<std::int32_t>("doorway id");
    d.pose = in.pose("doorway pose");
    const std::uint32_t m = in.count("doorway poses", 24);
    for (std::uint32_t j = 0; j < m; ++j) d.pose_array.push_back(in.pose("doorway pose"));
    d.oldest = in.get<std::uint32_t>("oldest");
    if (d.pose_array.empty() || d.oldest >= d.pose_array.size()) in.fail("doorway " + std::to_string(d.id) + ": bad pose window");
    if (d.id < 0 || d.id >= st.doorway_next_id) in.fail("doorway id " + std::to_string(d.id) + " not below the next id");
    d.counterpart_id = in.get<std::int32_t>("counterpart");
    d.this_room = in.get<std::int32_t>("this room");
    d.other_room = in.get<std::int32_t>("other room");
    d.detections = in.get<std::int32_t>("detections");
    st.doorways.push_back(d);
  }
  in.end();
  return st;
}

// ---- one room -------------------------------------------------------------------------------
const std::vector<std::string>& roomFileNames() {
  static const std::vector<std::string> names = {
      "room_state.bin",     "octomap.ot",     "slam_grid.bin",  "object_maps.bin",
      "room_types.bin",     "navigation_map.pgm", "navigation_map.yaml", "slam_map.pgm",
      "slam_map.yaml"};
  return names;
}

void writeRoomMaps(const mapping::RoomMapper& mapper, int room_id, const std::string& dir) {
  const std::size_t best = mapper.bestParticleIndex();
  const mapping::ParticleMaps& maps = mapper.maps(best);
  const slam::Particle& particle = mapper.slam().particle(best);
  RoomState st;
  st.room_id = room_id;
  st.pose = particle.pose;
  st.odometry = mapper.slam().lastOdometry();
  st.stamp = particle.node ? particle.node->stamp : 0.0;
  st.doorway_next_id = maps.doorways.nextId();
  st.doorways = maps.doorways.doorways();
  writeSynced(dir + "/room_state.bin", serializeRoomState(st));
  writeSynced(dir + "/octomap.ot", serializeOctree(maps.octo.tree()));
  writeSynced(dir + "/slam_grid.bin", serializeSlamGrid(particle.grid));
  writeSynced(dir + "/object_maps.bin", serializeObjectMaps(maps.objects));
  writeSynced(dir + "/room_types.bin", serializeRoomTypes(maps.room_types));
  // map_server views of the grids (people, map_server, rviz); the node restores the exact
  // SLAM grid from slam_grid.bin and recomputes the navigation map
  const slam::TernaryMap nav = mapper.navigationMap(best), slam_map = mapper.slamMap(best);
  mapping::writePgm(dir + "/navigation_map.pgm", nav);
  mapping::writeMapYaml(dir + "/navigation_map.yaml", "navigation_map.pgm", nav);
  mapping::writePgm(dir + "/slam_map.pgm", slam_map);
  mapping::writeMapYaml(dir + "/slam_map.yaml", "slam_map.pgm", slam_map);
  for (const char* f : {"/navigation_map.pgm", "/navigation_map.yaml", "/slam_map.pgm", "/slam_map.yaml"})
    syncPath(dir + f);
}

namespace {

// `read(file)`: the bytes of one file of the room directory
std::unique_ptr<mapping::RoomMapper> readRoomMapsFrom(
    const std::function<std::string(const std::string&)>& read, int room_id,
    const HybridMapperOptions& options, std::shared_ptr<const mapping::RoomTypeSensorModel> model) {
  const std::string base = roomDirName(room_id) + "/";
  const RoomState st = parseRoomState(read("room_state.bin"), base + "room_state.bin");
  if (st.room_id != room_id)
    throw MapFormatError(base + "room_state.bin: holds room " + std::to_string(st.room_id));
  mapping::ParticleMaps maps{mapping::OctoMapper(options.mapping.octo),
                             mapping::ObjectMapper(options.mapping.object),
                             mapping::RoomTypeMapper(options.mapping.room_type, model),
                             mapping::DoorwayMapper(options.mapping.doorway, room_id)};
  try {
    maps.octo.setTree(parseOctree(read("octomap.ot"), base + "octomap.ot"));
  } catch (const std::invalid_argument& e) {
    throw MapFormatError(base + "octomap.ot: " + e.what());
  }
  const slam::TiledGrid grid = parseSlamGrid(read("slam_grid.bin"), base + "slam_grid.bin", options.slam.delta);
  parseObjectMaps(read("object_maps.bin"), base + "object_maps.bin", &maps.objects);
  parseRoomTypes(read("room_types.bin"), base + "room_types.bin", &maps.room_types);
  maps.doorways.restore(st.doorways, st.doorway_next_id);
  slam::SlamOptions so = options.slam;
  so.seed += static_cast<std::uint64_t>(room_id);
  auto mapper = std::make_unique<mapping::RoomMapper>(options.mapping, so, std::move(model),
                                                      st.pose, room_id);
  mapper->restore(maps, grid, st.pose, st.odometry, st.stamp);
  return mapper;
}

}  // namespace

std::unique_ptr<mapping::RoomMapper> readRoomMaps(
    const std::string& dir, int room_id, const HybridMapperOptions& options,
    std::shared_ptr<const mapping::RoomTypeSensorModel> model) {
  const std::string base = roomDirName(room_id) + "/";
  return readRoomMapsFrom(
      [&](const std::string& f) { return readFile(dir + "/" + f, base + f); }, room_id, options,
      std::move(model));
}

// ---- the whole map --------------------------------------------------------------------
bool hasSavedMap(const std::string& dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(dir) / "manifest.yaml", ec);
}

std::size_t saveHybridMap(const HybridMapper& mapper, const std::string& dir_in) {
  if (!mapper.initialized()) throw std::runtime_error("no map yet: no scan was processed");
  if (dir_in.empty()) throw std::runtime_error("no map directory given");
  fs::path dir = fs::path(dir_in).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // a trailing slash
  const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
  std::error_code ec;
  const bool exists = fs::exists(dir, ec);
  if (exists) {
    if (!fs::is_directory(dir, ec))
      throw std::runtime_error(dir.string() + " exists and is not a directory: not overwritten");
    if (!fs::is_empty(dir, ec) && !hasSavedMap(dir.string()))
      throw std::runtime_error(dir.string() + " is not empty and holds no saved map (no "
                               "manifest.yaml): not overwritten");
  }
  fs::create_directories(parent, ec);
  const std::string stem = "." + dir.filename().string();
  const fs::path tmp = parent / (stem + ".tmp-" + std::to_string(::getpid()));
  const fs::path old = parent / (stem + ".old-" + std::to_string(::getpid()));
  fs::remove_all(tmp, ec);
  std::size_t total = 0;
  try {
    if (!fs::create_directory(tmp, ec) || ec)
      throw std::runtime_error("cannot create " + tmp.string() + ": " + ec.message());
    std::vector<std::string> files;
    const hybrid_map::TopologicalMap& topo = mapper.topology();
    writeSynced((tmp / "topology.yaml").string(), hybrid_map::serializeTopology(topo));
    files.push_back("topology.yaml");
    for (const hybrid_map::Room& r : topo.rooms()) {
      if (!r.visited) continue;
      const mapping::RoomMapper* m = mapper.roomMapper(r.id);
      if (m == nullptr) throw std::runtime_error("room " + std::to_string(r.id) + " has no maps");
      const fs::path rd = tmp / roomDirName(r.id);
      if (!fs::create_directory(rd, ec) || ec)
        throw std::runtime_error("cannot create " + rd.string() + ": " + ec.message());
      writeRoomMaps(*m, r.id, rd.string());
      syncPath(rd.string());
      for (const std::string& f : roomFileNames()) files.push_back(roomDirName(r.id) + "/" + f);
    }
    std::vector<ManifestEntry> entries;
    for (const std::string& f : files) {
      const std::string bytes = readFile((tmp / f).string(), f);
      entries.push_back({f, bytes.size(), fnv1a64(bytes)});
      total += bytes.size();
    }
    const std::string manifest = serializeManifest(entries);
    writeSynced((tmp / "manifest.yaml").string(), manifest);
    total += manifest.size();
    syncPath(tmp.string());
    // swap it in: atomically where the file system can exchange two names, else old
    // directory aside, new one in, old one removed (put back if the second rename fails)
    if (!exists) {
      if (std::rename(tmp.c_str(), dir.c_str()) != 0)
        throw std::runtime_error("cannot rename " + tmp.string() + " to " + dir.string() + ": " +
                                 std::strerror(errno));
    } else if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) == 0) {
      fs::remove_all(tmp, ec);  // now the previous map
    } else {
      fs::remove_all(old, ec);
      if (std::rename(dir.c_str(), old.c_str()) != 0)
        throw std::runtime_error("cannot move the previous map " + dir.string() + " aside: " +
                                 std::strerror(errno));
      if (std::rename(tmp.c_str(), dir.c_str()) != 0) {
        const int e = errno;
        std::rename(old.c_str(), dir.c_str());
        throw std::runtime_error("cannot rename " + tmp.string() + " to " + dir.string() + ": " +
                                 std::strerror(e));
      }
      fs::remove_all(old, ec);
    }
    syncPath(parent.string());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  return total;
}

void loadHybridMap(const std::string& dir, HybridMapper* mapper) {
  if (mapper == nullptr) throw std::invalid_argument("loadHybridMap: no mapper");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw MapFormatError(dir + ": no such map directory");
  const std::string manifest = readFile(dir + "/manifest.yaml", dir + "/manifest.yaml");
  const std::vector<ManifestEntry> entries = parseManifest(manifest, dir + "/manifest.yaml");
  // every file complete and unmodified before anything is parsed
  std::map<std::string, std::string> files;
  for (const ManifestEntry& e : entries) {
    const std::string name = dir + "/" + e.path;
    std::string bytes = readFile(name, name);
    if (bytes.size() != e.bytes)
      throw MapFormatError(name + ": " + std::to_string(bytes.size()) + " bytes, the manifest says " +
                           std::to_string(e.bytes) + " (truncated or partial)");
    if (fnv1a64(bytes) != e.checksum)
      throw MapFormatError(name + ": checksum differs from the manifest's (modified or corrupt)");
    files[e.path] = std::move(bytes);
  }
  if (!files.count("topology.yaml")) throw MapFormatError(dir + "/manifest.yaml: lists no topology.yaml");
  hybrid_map::TopologicalMap topo =
      hybrid_map::parseTopology(files["topology.yaml"], dir + "/topology.yaml", mapper->options().topology);
  std::map<int, std::unique_ptr<mapping::RoomMapper>> mappers;
  for (const hybrid_map::Room& r : topo.rooms()) {
    if (!r.visited) continue;
    for (const std::string& f : roomFileNames())
      if (!files.count(roomDirName(r.id) + "/" + f))
        throw MapFormatError(dir + "/" + roomDirName(r.id) + "/" + f +
                             ": missing from the manifest (visited room " + std::to_string(r.id) + ")");
    try {
      const std::string base = roomDirName(r.id) + "/";
      mappers[r.id] = readRoomMapsFrom(
          [&](const std::string& f) -> std::string { return files.at(base + f); }, r.id,
          mapper->options(), mapper->roomTypeModel());
    } catch (const MapFormatError& e) {
      throw MapFormatError(dir + "/" + e.what());
    }
  }
  try {
    mapper->restore(std::move(topo), std::move(mappers));
  } catch (const std::invalid_argument& e) {
    throw MapFormatError(dir + "/topology.yaml: " + e.what());
  }
}

}  // namespace hybrid_mapper
}  // namespace aos
