#include "active_object_search/mapping/detection_ranges.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace aos {
namespace mapping {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string withoutUnderscores(std::string s) {
  s.erase(std::remove(s.begin(), s.end(), '_'), s.end());
  return s;
}

std::vector<std::string> splitTabs(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto tab = line.find('\t', start);
    out.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) return out;
    start = tab + 1;
  }
}

std::string usedNames(const std::vector<ObjectClassName>& classes) {
  std::string s;
  for (const ObjectClassName& c : classes)
    if (c.object_id >= 0) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

}  // namespace

std::string normaliseClassName(const std::string& name) {
  std::string spaced;
  for (char ch : name) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    spaced += (c == '-' || c == '_') ? ' ' : c;
  }
  std::istringstream words(spaced);
  std::string word, out;
  while (words >> word) out += (out.empty() ? "" : "_") + word;
  return out;
}

std::vector<ObjectClassName> readObjectClassNames(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the object classes " + path);
  std::vector<ObjectClassName> classes;
  std::string line;
  int number = 0, used = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> row = splitTabs(line);
    const std::string where = path + ": line " + std::to_string(number) + ": ";
    if (row.size() != 4)
      throw std::runtime_error(where + "expected 4 tab-separated columns (name, coco id, "
                               "darknet name, used)");
    if (row[3] != "0" && row[3] != "1")
      throw std::runtime_error(where + "used flag must be 0 or 1, got '" + row[3] + "'");
    ObjectClassName c;
    c.name = row[0];
    c.darknet_name = row[2];
    c.object_id = row[3] == "1" ? used++ : -1;
    classes.push_back(c);
  }
  if (used != kObjectClasses)
    throw std::runtime_error(path + ": " + std::to_string(used) + " used classes, expected " +
                             std::to_string(kObjectClasses));
  return classes;
}

int objectClassId(const std::vector<ObjectClassName>& classes, const std::string& name) {
  // the keys of vocab.ObjectVocabulary: per row its official name (overwriting), its darknet
  // name and its official name without separators (each only where not yet taken)
  std::map<std::string, const ObjectClassName*> keys;
  for (const ObjectClassName& c : classes) {
    keys[normaliseClassName(c.name)] = &c;
    keys.emplace(normaliseClassName(c.darknet_name), &c);
    keys.emplace(withoutUnderscores(normaliseClassName(c.name)), &c);
  }
  const std::string key = normaliseClassName(name);
  auto it = keys.find(key);
  if (it == keys.end()) it = keys.find(withoutUnderscores(key));
  if (it == keys.end())
    throw std::invalid_argument("unknown object class '" + name + "'; valid classes: " +
                                usedNames(classes));
  if (it->second->object_id < 0)
    throw std::invalid_argument("object class '" + name + "' is not used by the search "
                                "(thesis Table 5.1); valid classes: " + usedNames(classes));
  return it->second->object_id;
}

void setDetectionRanges(ObjectMapperOptions* options, const DetectionRangeTable& table,
                        const std::vector<ObjectClassName>& classes, const std::string& parameter) {
  ObjectMapperOptions o = *options;
  auto range = [&](const std::string& entry) {
    const std::string where = parameter + "/" + entry;
    const auto& keys = table.at(entry);
    for (const auto& kv : keys)
      if (kv.first != "near" && kv.first != "far")
        throw std::invalid_argument(where + ": unknown key '" + kv.first + "' (near, far)");
    for (const char* k : {"near", "far"})
      if (!keys.count(k)) throw std::invalid_argument(where + ": missing " + k);
    const double near = keys.at("near"), far = keys.at("far");
    for (double v : {near, far})
      if (!std::isfinite(v) || v < 0.0)
        throw std::invalid_argument(where + ": near and far must be finite and >= 0 (near " +
                                    std::to_string(near) + ", far " + std::to_string(far) + ")");
    if (far < near)
      throw std::invalid_argument(where + ": far " + std::to_string(far) + " below near " +
                                  std::to_string(near));
    return std::make_pair(near, far);
  };
  if (table.count("default")) {
    const auto r = range("default");
    o.detection_near.fill(r.first);
    o.detection_far.fill(r.second);
  }
  for (const auto& kv : table) {
    if (kv.first == "default") continue;
    int id;
    try {
      id = objectClassId(classes, kv.first);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(parameter + "/" + kv.first + ": " + e.what());
    }
    const auto r = range(kv.first);
    o.detection_near[id] = r.first;
    o.detection_far[id] = r.second;
  }
  *options = o;
}

std::map<std::string, double> parseFlowMapping(const std::string& text, const std::string& parameter) {
  const std::string t = trim(text);
  if (t.size() < 2 || t.front() != '{' || t.back() != '}')
    throw std::invalid_argument(parameter + ": expected {near: N, far: F}, got '" + text + "'");
  std::map<std::string, double> out;
  std::istringstream items(t.substr(1, t.size() - 2));
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string::npos)
      throw std::invalid_argument(parameter + ": expected 'key: number', got '" + trim(item) + "'");
    const std::string key = trim(item.substr(0, colon)), value = trim(item.substr(colon + 1));
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (key.empty() || value.empty() || *end != '\0')
      throw std::invalid_argument(parameter + "/" + key + ": '" + value + "' is not a number");
    if (out.count(key)) throw std::invalid_argument(parameter + ": " + key + " given twice");
    out[key] = v;
  }
  return out;
}

}  // namespace mapping
}  // namespace aos
