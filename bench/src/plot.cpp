#include <covariant/bench/plot.h>

#include <covariant/util/output_file.h>

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <vector>

namespace covariant {

bool plotScaling(const nlohmann::ordered_json& rows, const std::string& pngPath) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    std::fprintf(stderr,
                 "bench: gnuplot is not installed, so no scaling plot was drawn "
                 "(apt-get install gnuplot-nox)\n");
    return false;
  }
  checkWritableTarget(pngPath);
  namespace fs = std::filesystem;
  const fs::path folder =
      fs::temp_directory_path() / ("covariant-plot-" + std::to_string(::getpid()));
  fs::create_directories(folder);
  std::vector<std::string> classes;
  std::map<std::string, std::string> data;
  for (const auto& row : rows) {
    const std::string name = row["transform_class"].get<std::string>();
    if (!data.count(name)) classes.push_back(name);
    data[name] += std::to_string(row["instances"].get<double>()) + " " +
                  std::to_string(row["mrays_per_second"].get<double>()) + " " +
                  std::to_string(row["build_seconds"].get<double>()) + "\n";
  }
  for (const std::string& name : classes) std::ofstream(folder / (name + ".dat")) << data[name];
  const std::string temporary = temporarySibling(pngPath);
  auto plots = [&](int column) {
    std::string text;
    for (std::size_t i = 0; i < classes.size(); ++i)
      text += (i ? ", " : "") + std::string("'") + (folder / (classes[i] + ".dat")).string() +
              "' using 1:" + std::to_string(column) + " with linespoints lw 2 title '" +
              classes[i] + "'";
    return text;
  };
  const fs::path script = folder / "scaling.gp";
  std::ofstream(script)
      << "set terminal pngcairo size 1200,500 enhanced font 'sans,11'\n"
      << "set output '" << temporary << "'\n"
      << "set multiplot layout 1,2 title 'covariant bench: instance scaling'\n"
      << "set logscale x\nset grid\nset key left bottom\nset xlabel 'instances'\n"
      << "set ylabel 'primary Mrays/s'\nset yrange [0:*]\nplot " << plots(2) << "\n"
      << "set logscale y\nset yrange [*:*]\nset key left top\nset ylabel 'build seconds'\nplot "
      << plots(3) << "\nunset multiplot\n";
  const int status = std::system(
      ("gnuplot '" + script.string() + "' 2>'" + (folder / "err.txt").string() + "'").c_str());
  std::error_code ec;
  if (status != 0 || !fs::exists(temporary)) {
    std::ifstream err(folder / "err.txt");
    const std::string message((std::istreambuf_iterator<char>(err)), {});
    fs::remove(temporary, ec);
    fs::remove_all(folder, ec);
    throw std::runtime_error("gnuplot failed: " + message);
  }
  fs::remove_all(folder, ec);
  commitTemporary(temporary, pngPath);
  return true;
}

}  // namespace covariant
