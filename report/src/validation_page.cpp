#include <covariant/report/validation_page.h>

#include <covariant/geometry/transform_class.h>
#include <covariant/renderer/difference_heat_map.h>
#include <covariant/renderer/versions.h>
#include <covariant/util/format_bytes.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include <covariant/report/report_images.h>

namespace covariant {

namespace {

// Instances listed in the per-instance table; a larger scene lists the first ones and says so.
constexpr std::size_t kMaxInstanceRows = 2000;
// Instances listed in a failing variant's section.
constexpr std::size_t kMaxFailingRows = 20;

const char* const kStyle = R"(<style>
body{font-family:system-ui,sans-serif;margin:2em auto;max-width:1200px;color:#222;line-height:1.4}
h1{margin-bottom:0}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:.25em .5em;text-align:left;vertical-align:top}
th{background:#f0f0f0}td.n{text-align:right;white-space:nowrap;font-variant-numeric:tabular-nums}
.pass{color:#116611;font-weight:bold}.fail{color:#aa1111;font-weight:bold}.measured{color:#885500;font-weight:bold}
.verdict{font-size:1.2em;padding:.6em 1em;border-radius:4px;margin:1em 0}
.verdict.pass{background:#e3f5e3}.verdict.fail{background:#fbe3e3}
tr.differs td{background:#fff2cc}tr.fails td{background:#fbd5d5}
p.lead{font-size:1.05em;max-width:60em}dl.terms dt{font-weight:bold;margin-top:.4em}dl.terms dd{margin-left:1.5em;max-width:60em}
#variants{font-size:.9em}td.what{min-width:18em}div.eq{font-size:.9em;color:#444;margin-top:.3em}
.scale{margin-left:2.5em}
figure img.crop{width:auto;image-rendering:pixelated}
.row{display:flex;gap:1em;flex-wrap:wrap;align-items:flex-start}
figure{margin:0}figure img{width:360px;height:auto;max-width:100%;display:block;border:1px solid #999}
figcaption{font-size:.9em;color:#444;max-width:360px}
.bar{position:relative;width:512px;height:2.4em;font-size:.8em}
.bar span{position:absolute;transform:translateX(-50%);white-space:nowrap}
.swatch{display:inline-block;width:1em;height:1em;border:1px solid #999;vertical-align:middle}
code{background:#f4f4f4;padding:0 .2em}
</style>
)";

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string number(double value, const char* format = "%.3g") {
  if (std::isinf(value)) return value > 0 ? "&infin;" : "-&infin;";
  if (std::isnan(value)) return "NaN";
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string cell(const std::string& html, bool numeric = false) {
  return numeric ? "<td class=\"n\">" + html + "</td>" : "<td>" + html + "</td>";
}

std::string headerRow(std::initializer_list<const char*> names) {
  std::string row = "<tr>";
  for (const char* name : names) row += std::string("<th>") + name + "</th>";
  return row + "</tr>\n";
}

std::string sceneName(const ValidationReport& report) {
  return report.scene.empty() ? std::string("(scene built in code)")
                              : std::filesystem::path(report.scene).filename().string();
}

// The instance's pointer in its file and its names; "#index" for scenes built in code.
std::string instanceName(const Scene& scene, std::size_t index) {
  const Instance& instance = scene.instances[index];
  return scene.describeInstance(index) + " (" + scene.prototypes[instance.prototype].name + ")";
}

bool anyMeasured(const ValidationReport& report) {
  for (const VariantComparison& c : report.variants)
    if (c.status == VariantStatus::kMeasured) return true;
  return false;
}

std::string code(const std::string& text) {
  return "<code>" + escaped(text) + "</code>";
}

// The registry's variants that are exact only for similarities, as a list of names.
std::string naiveNames(const ShadingRegistry& registry) {
  std::string names;
  for (const ShadingVariantInfo& info : registry.all())
    if (info.agreement == Agreement::kSimilarityOnly)
      names += (names.empty() ? "" : ", ") + code(info.name);
  return names;
}

// What is proven and why it matters, for a reader who has never heard of the project.
std::string opening(const ValidationPage& page) {
  const ValidationReport& r = *page.report;
  return "<p class=\"lead\">This page records one test of <b>covariant</b>, a ray tracer that "
         "draws "
         "every object as an <i>instance</i>: one mesh, shared, placed in the world by an affine "
         "map <code>x &#8614; A x + t</code>. Surface normals do not move with a surface the way "
         "its points do: they transform by the inverse transpose <code>A&#8315;&#7488;</code>. "
         "A renderer that gets this wrong still draws rotated and uniformly scaled objects "
         "correctly, and lights stretched or sheared ones wrongly, which is how the mistake "
         "survives in real programs. The test renders the scene " +
         code(sceneName(r)) +
         " several ways from the very same rays and samples, each computing the lighting in "
         "another space, and compares each picture with the world-space one, pixel by pixel. "
         "Where the mathematics is right they agree to within float rounding (the tolerance "
         "below), whatever the instances' transforms; the table of transform classes says which "
         "kinds this scene has, so a PASS here is evidence for exactly those.</p>\n";
}

std::string terms(const ValidationPage& page) {
  const ValidationReport& r = *page.report;
  const std::string naive = naiveNames(*page.registry);
  std::string html = "<dl class=\"terms\">\n<dt>" + code(r.reference) +
                     " (the reference)</dt><dd>shading in world space: each normal is mapped by "
                     "<code>A&#8315;&#7488;</code> and normalised, lights and eye are world "
                     "vectors. The textbook method; every other picture is compared with "
                     "it.</dd>\n<dt>variant</dt><dd>another way of computing the same lighting "
                     "(one row of the variant table), shaded from the same hits and shadow tests "
                     "as " +
                     code(r.reference) +
                     ", so that only its arithmetic differs. A variant <i>expected equal</i> must "
                     "agree with the reference on every pixel to within the tolerance, or the run "
                     "fails.</dd>\n";
  if (!naive.empty())
    html += "<dt>naive variant</dt><dd>" + naive +
            ": a common mistake, kept on purpose. It is exact only when every instance is a "
            "similarity (rigid motion, uniform scale, mirror); where some instance is stretched "
            "or sheared it is <i>measured</i>, never failed, and its pictures show what the "
            "mistake looks like.</dd>\n";
  html +=
      "<dt>tolerance</dt><dd>the largest absolute difference per linear RGB channel that "
      "counts as equal: " +
      number(r.tolerance) + " here (" + escaped(r.toleranceBasis) +
      "; unless given, it is the float rounding this scene's brightness, shininess and condition "
      "numbers can cause).</dd>\n</dl>\n";
  return html;
}

std::string runTable(const ValidationPage& page) {
  const ValidationReport& r = *page.report;
  const LibraryVersions versions = libraryVersions();
  std::string html = "<h2>The run</h2>\n<table>\n";
  auto row = [&](const char* name, const std::string& value) {
    html += std::string("<tr><th>") + name + "</th><td>" + value + "</td></tr>\n";
  };
  row("command", page.commandLine.empty() ? std::string("not recorded (called as a library)")
                                          : code(page.commandLine));
  std::string path = r.scene.empty() ? std::string("(built in code)") : code(r.scene);
  std::error_code ec;
  const std::string absolute =
      r.scene.empty() ? std::string() : std::filesystem::absolute(r.scene, ec).string();
  if (!ec && !absolute.empty() && absolute != r.scene) path += " (" + code(absolute) + ")";
  row("scene", path);
  row("SHA-256", r.sceneSha256.empty() ? "not computed" : code(r.sceneSha256));
  row("resolution", std::to_string(r.width) + " &times; " + std::to_string(r.height));
  row("samples per pixel", std::to_string(r.spp));
  row("integrator", r.integrator == Integrator::kPath
                        ? "path: every variant traces its own paths, up to " +
                              formatCount(std::uint64_t(r.maxBounces), "bounce")
                        : std::string("direct light"));
  row("seed", std::to_string(r.seed));
  row("tolerance",
      number(r.tolerance) +
          " (largest absolute difference per linear RGB channel) = " + escaped(r.toleranceBasis));
  row("reference", code(r.reference));
  row("versions", "covariant " + escaped(versions.covariant) + ", Embree " +
                      escaped(versions.embree) + ", OpenImageIO " + escaped(versions.openImageIO));
  row("date", escaped(page.date));
  row("threads", std::to_string(r.threads));
  return html + "</table>\n";
}

// "12 pixels over, largest difference 0.3" of a variant; NaN and infinity by name.
std::string figuresOf(const VariantComparison& c) {
  std::string text = formatCount(c.pixelsOverTolerance, "pixel") + " over, ";
  if (c.nonFinitePixels)
    return text + std::to_string(c.nonFinitePixels) + " of them with a NaN or infinite difference";
  return text + "largest difference " + number(c.maxAbsError);
}

// "a (12 pixels over, largest difference 0.3), b (...)": the variants of `status`.
std::string listOf(const ValidationReport& report, VariantStatus status) {
  std::string names;
  for (const VariantComparison& c : report.variants)
    if (c.status == status)
      names += (names.empty() ? "" : ", ") + code(c.name) + " (" + figuresOf(c) + ")";
  return names;
}

// The measured variants' part of the verdict.
std::string measuredSentence(const ValidationReport& report) {
  const std::size_t anisotropic = report.transforms.anisotropic;
  std::size_t measured = 0;
  for (const VariantComparison& c : report.variants)
    measured += c.status == VariantStatus::kMeasured;
  return std::string(measured == 1 ? " The naive variant " : " The naive variants ") +
         listOf(report, VariantStatus::kMeasured) + (measured == 1 ? " is" : " are") +
         " exact only for similarity transforms; " + std::to_string(anisotropic) + " of the " +
         std::to_string(report.transforms.rigid + report.transforms.similarity + anisotropic) +
         " instances are anisotropic, so they may differ and were measured, not judged.";
}

std::string verdict(const ValidationReport& report) {
  std::size_t equal = 0;
  for (const VariantComparison& c : report.variants) equal += c.expectedEqual;
  const std::string ref = code(report.reference);
  std::string text =
      report.pass
          ? "PASS: all " + std::to_string(equal) + " variants expected to equal " + ref +
                " agree with it to within the tolerance " + number(report.tolerance) + "."
          : "FAIL: expected to equal " + ref + " but differing by more than the tolerance " +
                number(report.tolerance) + ": " + listOf(report, VariantStatus::kFail) +
                ". The sections &ldquo;Where &hellip; fails&rdquo; below name the instances.";
  if (anyMeasured(report)) text += measuredSentence(report);
  return "<p class=\"verdict " + std::string(report.pass ? "pass" : "fail") + "\">" + text +
         "</p>\n";
}

std::string transformClasses(const ValidationPage& page) {
  const SceneInfo& t = page.report->transforms;
  std::string html = "<h2>Transform classes</h2>\n<table>\n" +
                     headerRow({"rigid", "similarity", "anisotropic", "mirrored (det A &lt; 0)"});
  html += "<tr>" + cell(std::to_string(t.rigid), true) + cell(std::to_string(t.similarity), true) +
          cell(std::to_string(t.anisotropic), true) + cell(std::to_string(t.mirror), true) +
          "</tr>\n</table>\n";
  if (!page.scene->instances.empty())
    html += "<p>Worst condition number (&sigma;<sub>max</sub>/&sigma;<sub>min</sub> of A) " +
            number(t.worstConditionNumber) + ", instance " +
            code(instanceName(*page.scene, t.worstConditionInstance)) + ".</p>\n";
  return html;
}

// Why a variant is expected to equal the reference, or may differ: a line or two; the instances
// it differs on are in the instance table.
std::string why(const ValidationPage& page, const ShadingVariantInfo& info,
                const VariantComparison& c) {
  if (info.agreement == Agreement::kAlways) return "exact for every affine transform";
  if (c.expectedEqual) return "exact for similarities, and every instance here is one";
  const SceneInfo& t = page.report->transforms;
  return "exact only for similarities; " + std::to_string(t.anisotropic) + " of the " +
         std::to_string(page.scene->instances.size()) + " instances are anisotropic";
}

const VariantComparison* comparisonOf(const ValidationReport& report, const std::string& name) {
  for (const VariantComparison& c : report.variants)
    if (c.name == name) return &c;
  return nullptr;
}

// Each equation of the variant written out, one per line; equations stated together (1, 2)
// share a line.
std::string equations(const ShadingVariantInfo& info) {
  std::vector<std::pair<std::string_view, std::string>> lines;  // text, "eq. 1, 2"
  for (const int n : info.equations) {
    const std::string_view text = equationFormula(n);
    auto same = std::find_if(lines.begin(), lines.end(),
                             [&](const auto& line) { return !text.empty() && line.first == text; });
    if (same != lines.end())
      same->second += ", " + std::to_string(n);
    else
      lines.emplace_back(text, "eq. " + std::to_string(n));
  }
  std::string html;
  for (const auto& [text, numbers] : lines)
    html += (html.empty() ? "" : "<br>") + numbers +
            (text.empty() ? std::string() : ": " + escaped(std::string(text)));
  return html;
}

std::string largestCell(const VariantComparison& c) {
  if (c.nonFinitePixels) return "NaN or &infin; in " + formatCount(c.nonFinitePixels, "pixel");
  return number(c.maxAbsError);
}

std::string variantRow(const ValidationPage& page, const ShadingVariantInfo& info) {
  const std::string name = "<td><code>" + escaped(info.name) + "</code></td>";
  const std::string about = "<td class=\"what\">" + escaped(info.description) +
                            "<div class=\"eq\">" + equations(info) + "</div></td>";
  const VariantComparison* c = comparisonOf(*page.report, info.name);
  if (!c)
    return "<tr>" + name + about + cell("reference") + cell("&mdash;") + cell("<b>reference</b>") +
           "<td colspan=\"5\"></td></tr>\n";
  const char* status = toString(c->status);
  return "<tr>" + name + about + cell(c->expectedEqual ? "equal" : "may differ") +
         "<td class=\"why\">" + why(page, info, *c) + "</td><td class=\"" + status + "\">" +
         status + "</td>" + cell(largestCell(*c), true) + cell(number(c->rmse), true) +
         cell(escaped(psnrText(c->psnrDb)), true) +
         cell(std::to_string(c->pixelsOverTolerance), true) +
         cell(std::to_string(c->geometricTies), true) + "</tr>\n";
}

std::string variantTable(const ValidationPage& page) {
  std::string html =
      "<h2>Variants</h2>\n<table id=\"variants\">\n<thead>" +
      headerRow({"variant", "what it computes, and the equations", "expected", "why", "status",
                 "max abs error", "RMSE", "PSNR dB", "pixels over tol.", "geometric ties"}) +
      "</thead>\n<tbody>\n";
  for (const ShadingVariantInfo& info : page.registry->all()) html += variantRow(page, info);
  return html + "</tbody>\n</table>\n<p>Subscript m is the instance's own (modeling) space, w " +
         "world space; A, t the instance's matrix and translation, C V the camera's " +
         "projection and view. PSNR is 20 log<sub>10</sub>(1/RMSE). Geometric ties are pixels " +
         "left out of the comparison: a sample saw another instance, triangle or set of lights " +
         "in the baked scene than in the instanced one, or grazed a surface, so float rounding " +
         "of the geometry, not the shading, decides it.</p>\n";
}
// --integrator path: where each variant's paths leave the reference's, bounce by bounce.
std::string pathForks(const ValidationPage& page) {
  const ValidationReport& r = *page.report;
  if (r.integrator != Integrator::kPath) return {};
  std::string html =
      "<h2>Paths</h2>\n<p>Every variant draws each bounce's direction in its own space from the "
      "same random numbers, and the renderer traces the world ray it gives. A cell counts the "
      "camera samples whose path first leaves <code>" +
      escaped(r.reference) +
      "</code>'s at that bounce (another instance or triangle, or one path ended), and in "
      "parentheses the ties among them: a decision of the sample (lobe, sampling frame's seam, "
      "horizon) within " +
      number(r.tieMargin) +
      " of its boundary, or a vertex found grazing or on a triangle's edge. Bounce 0 is the "
      "camera's hit. Tied pixels are pixels over the tolerance whose forked paths all forked at "
      "ties; they are left out of the comparison. Sensitive pixels are pixels over the "
      "tolerance that differ from <code>" +
      escaped(r.reference) + "</code> by no more than <code>" + escaped(r.reference) +
      "</code> differs from itself, within the tolerance, when every bounce direction of its "
      "paths is turned by " +
      number(r.sensitivityAngle) +
      " (the rounding of a direction), or whose paths forked where such a turned path had left "
      "the reference's already with a ray further off than the variant's: they are left out "
      "too.</p>\n<table id=\"paths\">\n"
      "<thead><tr><th>"
      "variant</th>";
  for (int k = 0; k <= r.maxBounces; ++k) html += "<th>bounce " + std::to_string(k) + "</th>";
  html += "<th>tied pixels</th><th>sensitive pixels</th></tr></thead>\n<tbody>\n";
  for (const VariantComparison& c : r.variants) {
    html += "<tr><td><code>" + escaped(c.name) + "</code></td>";
    for (const BounceForks& f : c.forks)
      html += cell(std::to_string(f.forks) + " (" + std::to_string(f.ties) + ")", true);
    html += cell(std::to_string(c.pathTies), true) + cell(std::to_string(c.sensitivityTies), true) +
            "</tr>\n";
  }
  return html + "</tbody>\n</table>\n";
}

std::string colourBar(const ReportImages& images, double tolerance) {
  std::string ticks;
  const double decades = kHeatMapDecadesBelow + kHeatMapDecadesAbove;
  for (int k = 0; k <= static_cast<int>(decades); ++k) {
    const double value = tolerance * std::pow(10.0, k - kHeatMapDecadesBelow);
    ticks += "<span style=\"left:" + number(100.0 * k / decades, "%.4g") + "%\">" +
             number(value, "%.0e") + (k == kHeatMapDecadesBelow ? " (tolerance)" : "") + "</span>";
  }
  char tie[8];
  std::snprintf(tie, sizeof tie, "#%02x%02x%02x", kTieColour[0], kTieColour[1], kTieColour[2]);
  return "<p>Heat maps: the largest channel of |variant &minus; reference| per pixel, on a log "
         "scale, over the reference at " +
         number(100.0 * double(kDimmedReference), "%.0f") +
         " % brightness (differences below the scale show the reference).</p>\n"
         "<div class=\"scale\"><img src=\"" +
         images.colourBar + "\" width=\"" + std::to_string(images.colourBarWidth) + "\" height=\"" +
         std::to_string(images.colourBarHeight) + "\" alt=\"colour bar\">\n<div class=\"bar\">" +
         ticks +
         "</div></div>\n<p>absolute error (linear RGB) &nbsp; <span class=\"swatch\" "
         "style=\"background:" +
         tie + "\"></span> geometric tie (left out of the comparison)</p>\n";
}

std::string figure(const std::string& uri, int width, int height, const std::string& caption) {
  return "<figure><img src=\"" + uri + "\" width=\"" + std::to_string(width) + "\" height=\"" +
         std::to_string(height) + "\" alt=\"" + escaped(caption) + "\"><figcaption>" +
         escaped(caption) + "</figcaption></figure>";
}

std::string pictures(const ValidationPage& page, const ReportImages& images) {
  const ValidationReport& r = *page.report;
  std::string html = "<h2>Images</h2>\n" + colourBar(images, r.tolerance);
  html += "<div class=\"row\">" +
          figure(images.reference, images.width, images.height, r.reference + " (reference)") +
          "</div>\n";
  for (std::size_t v = 0; v < r.variants.size(); ++v) {
    const VariantComparison& c = r.variants[v];
    html += "<h3><code>" + escaped(c.name) + "</code> &mdash; <span class=\"" + toString(c.status) +
            "\">" + toString(c.status) + "</span></h3>\n<p>" + escaped(c.reason) +
            ".</p>\n<div class=\"row\">";
    html += figure(images.variants[v], images.width, images.height, c.name);
    html += figure(images.heatMaps[v], images.width, images.height,
                   c.name + ": difference to " + r.reference);
    html += "</div>\n";
  }
  return html;
}

std::string cropFigure(const std::string& uri, const RegionCrop& crop, const std::string& caption) {
  return "<figure><img class=\"crop\" src=\"" + uri + "\" width=\"" + std::to_string(crop.width) +
         "\" height=\"" + std::to_string(crop.height) + "\" alt=\"" + escaped(caption) +
         "\"><figcaption>" + escaped(caption) + "</figcaption></figure>";
}

std::string failingInstanceRows(const Scene& scene, const VariantComparison& c) {
  std::string html;
  for (std::size_t k = 0; k < c.instancesOverTolerance.size() && k < kMaxFailingRows; ++k) {
    const InstanceDifference& d = c.instancesOverTolerance[k];
    const Instance& instance = scene.instances[d.instance];
    const std::string where = d.pointer.empty() ? "#" + std::to_string(d.instance) : d.pointer;
    html += "<tr>" + cell(code(where)) + cell(escaped(d.name)) +
            cell(escaped(scene.prototypes[instance.prototype].name)) +
            cell(std::string(toString(classify(instance.worldFromObject.A).metric))) +
            cell(number(d.conditionNumber, "%.4g"), true) + cell(std::to_string(d.pixels), true) +
            cell(number(d.maxAbsError), true) + "</tr>\n";
  }
  return html;
}

// Where a failing variant fails: its instances, most pixels first, and its worst region zoomed.
std::string failureSection(const ValidationPage& page, const VariantComparison& c,
                           const RegionCrop& crop) {
  const std::size_t n = c.instancesOverTolerance.size();
  std::string html = "<h2>Where <code>" + escaped(c.name) + "</code> fails</h2>\n<p>" +
                     formatCount(c.pixelsOverTolerance, "pixel") +
                     (c.pixelsOverTolerance == 1 ? " differs from " : " differ from ") +
                     code(page.report->reference) + " by more than the tolerance";
  if (c.nonFinitePixels)
    html += ", " + std::to_string(c.nonFinitePixels) +
            " of them by NaN or infinity (a NaN or "
            "infinite value in one image where the other has none)";
  html += "; they show " + std::to_string(n) + " instance" + (n == 1 ? "" : "s") +
          ", listed by their pixels over the tolerance. A pixel counts for every instance its "
          "samples hit in the reference's trace, so a pixel on an edge counts for both sides.";
  if (c.backgroundPixelsOverTolerance)
    html += " " + std::to_string(c.backgroundPixelsOverTolerance) +
            " of the pixels show no instance (every sample missed).";
  html += "</p>\n";
  if (n) {
    html += "<table class=\"failing\">\n" +
            headerRow({"instance", "name", "mesh", "class", "condition number",
                       "pixels over tolerance", "largest difference"}) +
            failingInstanceRows(*page.scene, c) + "</table>\n";
    if (n > kMaxFailingRows)
      html += "<p>The first " + std::to_string(kMaxFailingRows) + " of " + std::to_string(n) +
              "; <code>validate --json</code> lists " + std::to_string(kJsonInstancesListed) +
              ".</p>\n";
  }
  if (crop.reference.empty()) return html;
  const PixelRegion& r = crop.region;
  html += "<p>The worst region: pixels " + std::to_string(r.x) + "&ndash;" +
          std::to_string(r.x + r.width - 1) + " across, " + std::to_string(r.y) + "&ndash;" +
          std::to_string(r.y + r.height - 1) + " down (the " + std::to_string(r.width) +
          " &times; " + std::to_string(r.height) +
          " window with the most pixels over the tolerance), each pixel shown " +
          std::to_string(crop.zoom) + " &times; " + std::to_string(crop.zoom) + ".</p>\n" +
          "<div class=\"row\" id=\"crop-" + escaped(c.name) + "\">" +
          cropFigure(crop.reference, crop, page.report->reference + " (reference)") +
          cropFigure(crop.variant, crop, c.name) +
          cropFigure(crop.heatMap, crop, c.name + ": difference (colour bar under Images)") +
          "</div>\n";
  return html;
}

std::string failures(const ValidationPage& page, const ReportImages& images) {
  std::string html;
  const ValidationReport& r = *page.report;
  for (std::size_t v = 0; v < r.variants.size(); ++v)
    if (r.variants[v].status == VariantStatus::kFail)
      html += failureSection(page, r.variants[v], images.crops[v]);
  return html;
}

std::string culling(const ValidationPage& page) {
  const CullReport& k = *page.culling;
  std::string html = "<h2>Back-face culling of the same view</h2>\n<p>" +
                     std::to_string(k.triangles) + " triangles in " + std::to_string(k.instances) +
                     " instances classified from the eye in four " + "spaces";
  if (k.skippedInstances)
    html += " (" + std::to_string(k.skippedInstances) + " analytic-sphere instances skipped)";
  html += ".</p>\n<table>\n" + headerRow({"space", "back-facing", "ns/triangle"});
  for (const CullSpaceResult& s : k.spaces)
    html += "<tr>" + cell(std::string(toString(s.space))) +
            cell(std::to_string(s.backFacing), true) + cell(number(s.nsPerTriangle, "%.3f"), true) +
            "</tr>\n";
  html += "</table>\n<p class=\"" + std::string(k.disagreements ? "fail" : "pass") + "\">" +
          (k.disagreements ? std::to_string(k.disagreements) + " triangles disagree"
                           : std::string("The four spaces agree on every triangle")) +
          "</p><p>" + std::to_string(k.ties) + " ties (the eye on a triangle's plane to within " +
          "rounding) left out.</p>\n";
  return html;
}

// Per instance, the variants whose pixels over the tolerance show it, with their counts.
struct InstanceMarks {
  std::unordered_map<std::uint32_t, std::string> counts;  // "tangent 120, model-euclidean 80"
  std::unordered_set<std::uint32_t> failing;              // on a failing variant's pixels
  std::unordered_set<std::uint32_t> measured;             // on a measured variant's pixels
};

InstanceMarks marksOf(const ValidationReport& report) {
  InstanceMarks marks;
  for (const VariantComparison& c : report.variants)
    for (const InstanceDifference& d : c.instancesOverTolerance) {
      std::string& text = marks.counts[d.instance];
      text += (text.empty() ? "" : ", ") + c.name + " " + std::to_string(d.pixels);
      (c.status == VariantStatus::kFail ? marks.failing : marks.measured).insert(d.instance);
    }
  return marks;
}

std::string instanceRow(const Scene& scene, std::size_t i, const InstanceMarks& marks,
                        bool markMeasured) {
  const Instance& instance = scene.instances[i];
  const TransformClass c = classify(instance.worldFromObject.A);
  const auto index = static_cast<std::uint32_t>(i);
  const char* row = marks.failing.count(index)                    ? "<tr class=\"fails\">"
                    : markMeasured && marks.measured.count(index) ? "<tr class=\"differs\">"
                                                                  : "<tr>";
  const auto counts = marks.counts.find(index);
  return std::string(row) + cell(escaped(scene.describeInstance(i))) +
         cell(escaped(scene.prototypes[instance.prototype].name)) +
         cell(std::string(toString(c.metric))) + cell(c.mirror ? "yes" : "no") +
         cell(number(conditionNumber(instance.worldFromObject.A), "%.4g"), true) +
         cell(counts == marks.counts.end() ? std::string() : escaped(counts->second)) + "</tr>\n";
}

std::string instanceTable(const ValidationPage& page) {
  const Scene& scene = *page.scene;
  const InstanceMarks marks = marksOf(*page.report);
  // Marking the instances a naive variant differs on tells something only when some are not.
  const bool markMeasured =
      !marks.measured.empty() && marks.measured.size() < scene.instances.size();
  std::string html =
      "<h2>Instances</h2>\n<p>The last column counts, per variant, the pixels over "
      "the tolerance that show the instance.";
  if (!marks.failing.empty()) html += " Red: instances where a variant expected equal fails.";
  if (markMeasured) html += " Yellow: instances where a naive variant differs.";
  html +=
      "</p>\n<table id=\"instances\">\n" + headerRow({"instance", "mesh", "class", "mirror",
                                                      "condition number", "pixels over tolerance"});
  for (std::size_t i = 0; i < scene.instances.size() && i < kMaxInstanceRows; ++i)
    html += instanceRow(scene, i, marks, markMeasured);
  html += "</table>\n";
  if (scene.instances.size() > kMaxInstanceRows)
    html += "<p>The first " + std::to_string(kMaxInstanceRows) + " of " +
            std::to_string(scene.instances.size()) + " instances.</p>\n";
  return html;
}

}  // namespace

std::string validationPageHtml(const ValidationPage& page) {
  if (!page.report || !page.scene || !page.registry || !page.culling)
    throw std::invalid_argument("validationPageHtml: incomplete page");
  const ReportImages images = encodeReportImages(*page.report);
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
         "covariant validation: " +
         escaped(sceneName(*page.report)) + "</title>\n" + kStyle + "</head>\n<body>\n<h1>" +
         "covariant validation: " + escaped(sceneName(*page.report)) + "</h1>\n" + opening(page) +
         verdict(*page.report) + terms(page) + runTable(page) + transformClasses(page) +
         variantTable(page) + pathForks(page) + failures(page, images) + pictures(page, images) +
         culling(page) + instanceTable(page) + "</body>\n</html>\n";
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &utc);
  return text;
}

}  // namespace covariant
