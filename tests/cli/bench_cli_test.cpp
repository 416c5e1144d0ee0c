// `covariant bench --quick` end to end: every documented section with its rows, plus the plot. No
// figure is asserted (benchmarks measure; tests never time things), only that each was measured.

#include <covariant/renderer/shading_registry.h>

#include <gtest/gtest.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "child_process.h"
#include "cli_runner.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;

// Every spread marked noisy, by its JSON pointer.
std::vector<std::string> noisySpreads(const nlohmann::json& report) {
  std::vector<std::string> noisy;
  const nlohmann::json flat = report.flatten();
  for (const auto& [pointer, value] : flat.items())
    if (pointer.size() > 6 && pointer.substr(pointer.size() - 6) == "/noisy" && value == true)
      noisy.push_back(pointer.substr(0, pointer.size() - 6));
  return noisy;
}

// The JSON on stdout (`--json -`), the tables on stderr, the plot only where --plot says.
TEST(BenchCli, QuickRunWritesEverySection) {
  test::ScratchFolder scratch("bench_cli");
  const fs::path plot = scratch.path / "plots" / "scaling.png";
  fs::create_directories(plot.parent_path());
  const auto r = test::runCli("bench --quick --json - --plot '" + plot.string() + "'", scratch.path,
                              "cd '" + scratch.path.string() + "' &&");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(nlohmann::json::accept(r.out)) << "stdout holds the JSON alone:\n" << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NE(r.err.find("normal_matrix ("), std::string::npos) << "the tables go to stderr";

  std::vector<std::string> methods;
  for (const auto& row : j.at("normal_matrix")) {
    methods.push_back(row.at("method"));
    EXPECT_GT(row.at("ns_per_instance").get<double>(), 0.0);
    EXPECT_GE(row.at("spread").at("repetitions").get<int>(), 3);
  }
  EXPECT_EQ(methods, (std::vector<std::string>{"inverse-4x4", "inverse-3x3", "adjoint", "rigid"}));
  EXPECT_GT(j.at("hit_transform").at("ns_per_hit").get<double>(), 0.0);
  EXPECT_GT(j.at("sampler").at("ns_per_sample").get<double>(), 0.0);

  std::vector<std::string> spaces, registered;
  for (const auto& row : j.at("shading")) {
    spaces.push_back(row.at("space"));
    EXPECT_GT(row.at("ns_per_sample").get<double>(), 0.0);
    EXPECT_GE(row.at("spread").at("repetitions").get<int>(), 3);
  }
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  for (const ShadingVariantInfo& info : registry.all()) registered.push_back(info.name);
  EXPECT_EQ(spaces, registered) << "one row per registered variant, in registry order";
  std::vector<std::string> ggxSpaces;
  for (const auto& row : j.at("shading_ggx")) {
    ggxSpaces.push_back(row.at("space"));
    EXPECT_GT(row.at("ns_per_sample").get<double>(), 0.0);
    EXPECT_GE(row.at("spread").at("repetitions").get<int>(), 3);
  }
  EXPECT_EQ(ggxSpaces, registered) << "the GGX rows beside Blinn-Phong's, one per variant";
  EXPECT_NE(r.err.find("shading_ggx ("), std::string::npos);

  std::vector<std::string> cullSpaces;
  for (const auto& row : j.at("culling")) {
    cullSpaces.push_back(row.at("space"));
    EXPECT_GT(row.at("ns_per_triangle").get<double>(), 0.0);
  }
  EXPECT_EQ(cullSpaces, (std::vector<std::string>{"modeling", "world", "viewing", "clipping"}));

  const auto& t = j.at("traversal");
  EXPECT_GT(t.at("bare_embree_mrays_per_second").get<double>(), 0.0);
  EXPECT_GT(t.at("renderer_mrays_per_second").get<double>(), 0.0);
  EXPECT_TRUE(t.at("overhead").is_number());

  std::set<std::string> classes;
  for (const auto& row : j.at("scaling")) {
    classes.insert(row.at("transform_class").get<std::string>());
    EXPECT_GT(row.at("build_seconds").get<double>(), 0.0);
    EXPECT_GT(row.at("mrays_per_second").get<double>(), 0.0);
    EXPECT_GT(row.at("bytes_per_instance").get<double>(), 0.0);
    EXPECT_GT(row.at("flattened_bytes").get<double>(), 0.0);
  }
  EXPECT_EQ(classes, (std::set<std::string>{"rigid", "uniform", "anisotropic", "shear", "mirror"}));
  EXPECT_EQ(j.at("scaling").size(), 15u) << "5 classes x 3 instance counts in --quick";

  // The fixed-view ratios are the scaling rows' own medians, 10^4 over 10^2 in --quick.
  std::map<std::pair<std::string, std::size_t>, double> rate;
  for (const auto& row : j.at("scaling"))
    rate[{row.at("transform_class"), row.at("instances")}] = row.at("mrays_per_second");
  std::set<std::string> ratioClasses;
  for (const auto& ratio : j.at("scaling_ratios")) {
    const std::string kind = ratio.at("transform_class");
    ratioClasses.insert(kind);
    EXPECT_EQ(ratio.at("low_instances"), 100);
    EXPECT_EQ(ratio.at("high_instances"), 10000);
    const double expected = rate[{kind, 10000}] / rate[{kind, 100}];
    EXPECT_DOUBLE_EQ(ratio.at("mrays_ratio").get<double>(), expected) << kind;
    EXPECT_LE(ratio.at("range").at(0).get<double>(), ratio.at("mrays_ratio").get<double>());
    EXPECT_GE(ratio.at("range").at(1).get<double>(), ratio.at("mrays_ratio").get<double>());
  }
  EXPECT_EQ(ratioClasses, classes);

  // Embree's viewer side by side when it is installed, else a reason.
  const auto& viewer = j.at("embree_viewer");
  if (std::system("command -v viewer >/dev/null 2>&1") == 0) {
    ASSERT_FALSE(viewer.contains("skipped")) << viewer.dump();
    EXPECT_EQ(viewer.at("instances"), 10000);
    EXPECT_GT(viewer.at("viewer_mrays_per_second").get<double>(), 0.0);
    EXPECT_GT(viewer.at("covariant_mrays_per_second").get<double>(), 0.0);
    const auto& ratio = viewer.at("spread").at("ratio");
    EXPECT_GE(viewer.at("ratio").get<double>(), ratio.at("min").get<double>());
    EXPECT_LE(viewer.at("ratio").get<double>(), ratio.at("max").get<double>());
    EXPECT_NE(r.err.find("covariant/viewer"), std::string::npos);
  } else {
    EXPECT_NE(viewer.at("skipped").get<std::string>().find("not installed"), std::string::npos);
    EXPECT_NE(r.err.find("embree_viewer: skipped"), std::string::npos);
  }

  // Cycles side by side when Blender is installed, else a reason (BenchCli.CyclesSection*).
  const auto& cycles = j.at("cycles");
  if (std::system("command -v blender >/dev/null 2>&1") == 0) {
    ASSERT_FALSE(cycles.contains("skipped")) << cycles.dump();
    // The grid as glTF nodes (Blender's importer) and as geometry nodes, each with its rows.
    const auto& scenes = cycles.at("scenes");
    ASSERT_EQ(scenes.size(), 2u) << cycles.dump();
    EXPECT_EQ(scenes[0].at("route"), "glTF nodes");
    EXPECT_EQ(scenes[1].at("route"), "geometry nodes");
    for (const auto& scene : scenes) {
      ASSERT_FALSE(scene.contains("skipped")) << scene.dump();
      EXPECT_EQ(scene.at("instances"), 1000);
      EXPECT_GT(scene.at("blender_peak_rss_bytes").get<double>(), 0.0);
      EXPECT_GT(scene.at("covariant_peak_rss_bytes").get<double>(), 0.0);
      const auto& rows = scene.at("rows");
      ASSERT_FALSE(rows.empty());
      EXPECT_EQ(rows[0].at("integrator"), "direct");
      EXPECT_EQ(rows[0].at("max_bounces"), 0);
      for (const auto& row : rows) {
        EXPECT_GT(row.at("cycles_msamples_per_second").get<double>(), 0.0);
        EXPECT_GT(row.at("covariant_msamples_per_second").get<double>(), 0.0);
        const auto& ratio = row.at("spread").at("ratio");
        EXPECT_GE(row.at("ratio").get<double>(), ratio.at("min").get<double>());
        EXPECT_LE(row.at("ratio").get<double>(), ratio.at("max").get<double>());
      }
    }
    EXPECT_NE(r.err.find("covariant/Cycles"), std::string::npos);
  } else {
    EXPECT_NE(cycles.at("skipped").get<std::string>().find("not installed"), std::string::npos);
  }

  // A busy machine is named: every noisy spread is listed, and the run warns when there is one.
  const std::vector<std::string> noisy = noisySpreads(j);
  EXPECT_EQ(j.at("noisy_figures").get<std::vector<std::string>>().size(), noisy.size());
  EXPECT_EQ(r.err.find("warning: " + std::to_string(noisy.size()) + " figures spread over 10%") !=
                std::string::npos,
            !noisy.empty())
      << r.err;

  // The scaling plot only where --plot names it, unless gnuplot is missing, which the run says.
  EXPECT_FALSE(fs::exists(scratch.path / "bench-scaling.png")) << "no plot unless asked";
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    ASSERT_TRUE(fs::exists(plot));
    EXPECT_EQ(test::slurp(plot).substr(1, 3), "PNG");
  } else {
    EXPECT_NE(r.err.find("gnuplot is not installed"), std::string::npos);
  }
}

// --sections runs those alone, in the usual order; --scaling-counts sets the scaling rows (sorted,
// each once), and the ratios are left out when those rows lack the counts they divide.
TEST(BenchCli, SectionsAndScalingCountsChooseWhatRuns) {
  test::ScratchFolder scratch("bench_cli_sections");
  const auto r = test::runCli(
      "bench --quick --sections scaling,normal_matrix --scaling-counts 100,1,100 --json -",
      scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::ordered_json::parse(r.out);
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"quick", "hardware_threads", "normal_matrix", "scaling",
                                            "scaling_ratios", "peak_rss_bytes", "noisy_figures",
                                            "seconds"}));
  std::map<std::string, std::vector<std::size_t>> counts;
  for (const auto& row : j.at("scaling"))
    counts[row.at("transform_class")].push_back(row.at("instances"));
  EXPECT_EQ(counts.size(), 5u);
  for (const auto& [kind, rows] : counts)
    EXPECT_EQ(rows, (std::vector<std::size_t>{1, 100})) << kind;
  EXPECT_TRUE(j.at("scaling_ratios").empty()) << "--quick divides 10^4 by 10^2";
  EXPECT_NE(r.err.find("no ratios: they need rows of both 100 and 10000 instances"),
            std::string::npos);
  EXPECT_NE(r.err.find("peak resident set"), std::string::npos);
}

// Without blender on the PATH the cycles section says so, and the run goes on.
TEST(BenchCli, CyclesSectionSkippedWithoutBlender) {
  test::ScratchFolder scratch("bench_cli_no_blender");
  const auto r = test::runCli("bench --quick --sections cycles --json -", scratch.path,
                              "PATH='" + scratch.path.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("cycles").at("skipped"), "Blender is not installed (apt-get install blender)");
  EXPECT_NE(r.err.find("cycles: skipped, Blender is not installed"), std::string::npos) << r.err;
}

// A Blender that renders nothing is named with the last line it printed, and skipped.
TEST(BenchCli, CyclesSectionSkippedWhenBlenderFails) {
  test::ScratchFolder scratch("bench_cli_bad_blender");
  const fs::path fake = scratch.path / "bin" / "blender";
  fs::create_directories(fake.parent_path());
  std::ofstream(fake) << "#!/bin/sh\n"
                         "if [ \"$1\" = --version ]; then echo 'Blender 3.4.1'; exit 0; fi\n"
                         "echo 'Error: no GPU today'; exit 1\n";
  fs::permissions(fake, fs::perms::owner_all);
  const auto r = test::runCli("bench --quick --sections cycles --json -", scratch.path,
                              "PATH='" + fake.parent_path().string() + ":/usr/bin:/bin'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("cycles").at("skipped"),
            "Blender 3.4.1 gave no render time (the last line of its output: \"Error: no GPU "
            "today\")");
}

// Scaling rows too large for the memory there is are exit 3 before anything is measured.
TEST(BenchCli, ScalingCountsBeyondMemoryFailBeforeMeasuring) {
  if (test::kAddressSanitizer) GTEST_SKIP() << "ulimit -v and AddressSanitizer exclude each other";
  test::ScratchFolder scratch("bench_cli_memory");
  const auto r =
      test::runCli("bench --quick --scaling-counts 100,50000000 --json out.json", scratch.path,
                   "cd '" + scratch.path.string() + "' && ulimit -v 4000000 &&");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(
      r.err.find("error: --scaling-counts: the scaling row of 50000000 instances needs about"),
      std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("normal_matrix"), std::string::npos) << "nothing was measured";
  EXPECT_TRUE(test::folderListing(scratch.path).empty()) << "no report";
}

TEST(BenchCli, UnwritableReportFailsBeforeMeasuring) {
  test::ScratchFolder scratch("bench_cli_bad");
  const auto r = test::runCli(
      "bench --quick --json '" + (scratch.path / "no" / "b.json").string() + "'", scratch.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out.find("normal_matrix"), std::string::npos) << "nothing was measured";
}

}  // namespace
}  // namespace covariant
