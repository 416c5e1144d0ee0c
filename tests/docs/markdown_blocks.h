#pragma once

// The fenced code blocks of the documentation (README.md and docs/*.md), for the docs tests.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

namespace covariant::test {

struct FencedBlock {
  std::filesystem::path document;  // relative to the source folder, e.g. docs/scene-format.md
  int line = 0;                    // of the opening fence, 1-based
  std::string language;            // first word of the info string: json, sh, bash ...
  std::string fileName;            // second word, if any: ```json my-scene.json
  std::string text;

  // "docs_scene_format_md_line14": a test name (letters, digits and underscores only).
  std::string testName() const {
    std::string name = document.string() + "_line" + std::to_string(line);
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
  }
};

// gtest prints a parameter this way: where the block is.
inline void PrintTo(const FencedBlock& block, std::ostream* out) {
  *out << block.document.string() << ":" << block.line;
}

// Blocks fenced with ``` at the start of a line, in the order written.
inline std::vector<FencedBlock> readFencedBlocks(const std::filesystem::path& root,
                                                 const std::filesystem::path& document) {
  std::ifstream in(root / document);
  std::vector<FencedBlock> blocks;
  std::string line;
  bool inside = false;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.rfind("```", 0) != 0) {
      if (inside) blocks.back().text += line + "\n";
      continue;
    }
    if (inside) {
      inside = false;
      continue;
    }
    inside = true;
    FencedBlock block{document, number, {}, {}, {}};
    std::size_t at = 3;
    auto word = [&line, &at] {
      while (at < line.size() && line[at] == ' ') ++at;
      const std::size_t start = at;
      while (at < line.size() && line[at] != ' ') ++at;
      return line.substr(start, at - start);
    };
    block.language = word();
    block.fileName = word();
    blocks.push_back(block);
  }
  return blocks;
}

// README.md, then docs/*.md in name order.
inline std::vector<std::filesystem::path> documentationFiles(const std::filesystem::path& root) {
  std::vector<std::filesystem::path> files{"README.md"};
  std::vector<std::filesystem::path> docs;
  for (const auto& entry : std::filesystem::directory_iterator(root / "docs"))
    if (entry.path().extension() == ".md")
      docs.push_back(std::filesystem::relative(entry.path(), root));
  std::sort(docs.begin(), docs.end());
  files.insert(files.end(), docs.begin(), docs.end());
  return files;
}

inline std::vector<FencedBlock> documentationBlocks(const std::filesystem::path& root,
                                                    const std::string& language) {
  std::vector<FencedBlock> out;
  for (const auto& document : documentationFiles(root))
    for (FencedBlock& block : readFencedBlocks(root, document))
      if (block.language == language) out.push_back(std::move(block));
  return out;
}

}  // namespace covariant::test
