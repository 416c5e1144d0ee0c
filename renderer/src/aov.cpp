#include <covariant/renderer/aov.h>

#include <covariant/util/input_error.h>
#include <covariant/util/nearest_name.h>

#include <sstream>

namespace covariant {

namespace {

struct AovName {
  const char* name;
  Aov bit;
};
constexpr AovName kAovNames[] = {{"normal", kAovNormal},
                                 {"geometric-normal", kAovGeometricNormal},
                                 {"depth", kAovDepth},
                                 {"position", kAovPosition},
                                 {"instance", kAovInstance}};

}  // namespace

std::vector<std::string> aovNames() {
  std::vector<std::string> names;
  for (const AovName& aov : kAovNames) names.push_back(aov.name);
  return names;
}

namespace {

unsigned parseAov(const std::string& name) {
  if (name == "all") return kAllAovs;
  for (const AovName& aov : kAovNames)
    if (name == aov.name) return aov.bit;
  std::vector<std::string> known = aovNames();
  known.push_back("all");
  throw InputError("", "unknown AOV '" + name + "' " + nameHint(name, known));
}

}  // namespace

unsigned parseAovList(const std::string& list) {
  unsigned aovs = 0;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto first = item.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    aovs |= parseAov(item.substr(first, item.find_last_not_of(" \t") + 1 - first));
  }
  return aovs;
}

std::vector<std::string> aovNames(unsigned aovs) {
  std::vector<std::string> names;
  for (const AovName& aov : kAovNames)
    if (aovs & aov.bit) names.push_back(aov.name);
  return names;
}

std::vector<std::string> aovChannelNames(unsigned aovs) {
  std::vector<std::string> names;
  if (aovs & kAovNormal) names.insert(names.end(), {"N.X", "N.Y", "N.Z"});
  if (aovs & kAovGeometricNormal) names.insert(names.end(), {"Ng.X", "Ng.Y", "Ng.Z"});
  if (aovs & kAovDepth) names.push_back("Z");
  if (aovs & kAovPosition) names.insert(names.end(), {"P.X", "P.Y", "P.Z"});
  if (aovs & kAovInstance) names.push_back("instance");
  return names;
}

}  // namespace covariant
