#include <covariant/report/validation_page.h>

#include <covariant/geometry/transform_class.h>
#include <covariant/renderer/difference_heat_map.h>
#include <covariant/renderer/versions.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <covariant/report/report_images.h>

namespace covariant {

namespace {

// Instances listed in the per-instance table; a larger scene lists the first ones and says so.
constexpr std::size_t kMaxInstanceRows = 2000;
// Instances named in a may-differ variant's "why".
constexpr std::size_t kMaxNamedInstances = 8;

const char* const kStyle = R"(<style>
body{font-family:system-ui,sans-serif;margin:2em auto;max-width:1200px;color:#222;line-height:1.4}
h1{margin-bottom:0}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:.25em .5em;text-align:left;vertical-align:top}
th{background:#f0f0f0}td.n{text-align:right;white-space:nowrap;font-variant-numeric:tabular-nums}
.pass{color:#116611;font-weight:bold}.fail{color:#aa1111;font-weight:bold}.measured{color:#885500;font-weight:bold}
.verdict{font-size:1.2em;padding:.6em 1em;border-radius:4px;margin:1em 0}
.verdict.pass{background:#e3f5e3}.verdict.fail{background:#fbe3e3}
tr.differs td{background:#fff2cc}
.row{display:flex;gap:1em;flex-wrap:wrap;align-items:flex-start}
figure{margin:0}figure img,figure .reference-copy{width:360px;height:auto;max-width:100%;display:block;border:1px solid #999}
figcaption{font-size:.9em;color:#444;max-width:360px}
.reference-copy{background-size:100% 100%}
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

std::vector<std::size_t> anisotropicInstances(const Scene& scene) {
  std::vector<std::size_t> found;
  for (std::size_t i = 0; i < scene.instances.size(); ++i)
    if (!classify(scene.instances[i].worldFromObject.A).isSimilarity()) found.push_back(i);
  return found;
}

bool anyMeasured(const ValidationReport& report) {
  for (const VariantComparison& c : report.variants)
    if (c.status == VariantStatus::kMeasured) return true;
  return false;
}

std::string header(const ValidationPage& page) {
  const ValidationReport& r = *page.report;
  const LibraryVersions versions = libraryVersions();
  std::string html = "<h1>covariant validation: " + escaped(sceneName(r)) + "</h1>\n<table>\n";
  auto row = [&](const char* name, const std::string& value) {
    html += std::string("<tr><th>") + name + "</th><td>" + value + "</td></tr>\n";
  };
  row("scene", "<code>" + escaped(r.scene) + "</code>");
  row("SHA-256", r.sceneSha256.empty() ? "not computed" : "<code>" + r.sceneSha256 + "</code>");
  row("resolution", std::to_string(r.width) + " &times; " + std::to_string(r.height));
  row("samples per pixel", std::to_string(r.spp));
  row("seed", std::to_string(r.seed));
  row("tolerance", number(r.tolerance) + " (largest absolute difference per linear RGB channel)");
  row("reference", "<code>" + escaped(r.reference) + "</code>");
  row("versions", "covariant " + escaped(versions.covariant) + ", Embree " +
                      escaped(versions.embree) + ", OpenImageIO " + escaped(versions.openImageIO));
  row("date", escaped(page.date));
  row("threads", std::to_string(r.threads));
  return html + "</table>\n";
}

// "a (12 pixels, largest difference 0.3), b (...)": the variants of `status` with their figures.
std::string listOf(const ValidationReport& report, VariantStatus status) {
  std::string names;
  for (const VariantComparison& c : report.variants)
    if (c.status == status)
      names += (names.empty() ? "" : ", ") + ("<code>" + escaped(c.name) + "</code>") + " (" +
               std::to_string(c.pixelsOverTolerance) + " pixels over, largest difference " +
               number(c.maxAbsError) + ")";
  return names;
}

// The measured variants' part of the verdict: which differ, and the instances that explain it.
std::string measuredSentence(const ValidationReport& report) {
  const std::size_t anisotropic = report.transforms.anisotropic;
  return " The naive variants " + listOf(report, VariantStatus::kMeasured) +
         " are exact only for similarity transforms; " + std::to_string(anisotropic) + " of the " +
         std::to_string(report.transforms.rigid + report.transforms.similarity + anisotropic) +
         " instances are anisotropic, so they may differ and were measured, not judged.";
}

std::string verdict(const ValidationReport& report) {
  std::size_t equal = 0;
  for (const VariantComparison& c : report.variants) equal += c.expectedEqual;
  const std::string ref = "<code>" + escaped(report.reference) + "</code>";
  std::string text =
      report.pass
          ? "PASS: all " + std::to_string(equal) + " variants expected to equal " + ref +
                " agree with it to within the tolerance " + number(report.tolerance) + "."
          : "FAIL: expected to equal " + ref + " but differing by more than the tolerance " +
                number(report.tolerance) + ": " + listOf(report, VariantStatus::kFail) + ".";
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
    html += "<p>Worst condition number " + number(t.worstConditionNumber) + ", instance <code>" +
            escaped(instanceName(*page.scene, t.worstConditionInstance)) + "</code>.</p>\n";
  return html;
}

// Why a variant is expected to equal the reference, or may differ (and because of which
// instances).
std::string why(const ValidationPage& page, const ShadingVariantInfo& info,
                const VariantComparison& c) {
  if (info.agreement == Agreement::kAlways) return "exact for every affine transform";
  if (c.expectedEqual) return "exact for similarities, and every instance here is one";
  const std::vector<std::size_t> culprits = anisotropicInstances(*page.scene);
  std::string names;
  for (std::size_t k = 0; k < culprits.size() && k < kMaxNamedInstances; ++k)
    names +=
        (k ? ", " : "") + ("<code>" + escaped(instanceName(*page.scene, culprits[k])) + "</code>");
  if (culprits.size() > kMaxNamedInstances)
    names += " and " + std::to_string(culprits.size() - kMaxNamedInstances) + " more";
  return "exact only for similarities; differs on the " + std::to_string(culprits.size()) +
         " anisotropic instance" + (culprits.size() == 1 ? "" : "s") + ": " + names;
}

const VariantComparison* comparisonOf(const ValidationReport& report, const std::string& name) {
  for (const VariantComparison& c : report.variants)
    if (c.name == name) return &c;
  return nullptr;
}

std::string variantRow(const ValidationPage& page, const ShadingVariantInfo& info) {
  const std::string name = "<td><code>" + escaped(info.name) + "</code></td>";
  const std::string about = cell(escaped(info.description)) + cell(escaped(equationList(info)));
  const VariantComparison* c = comparisonOf(*page.report, info.name);
  if (!c)
    return "<tr>" + name + about + cell("reference") + cell("&mdash;") + cell("<b>reference</b>") +
           "<td colspan=\"6\"></td></tr>\n";
  const char* status = toString(c->status);
  return "<tr>" + name + about + cell(c->expectedEqual ? "equal" : "may differ") +
         cell(why(page, info, *c)) + "<td class=\"" + status + "\">" + status + "</td>" +
         cell(number(c->maxAbsError), true) + cell(number(c->rmse), true) +
         cell(number(c->psnrDb, "%.1f"), true) +
         cell(std::to_string(c->pixelsOverTolerance), true) +
         cell(std::to_string(c->geometricTies), true) + "</tr>\n";
}

std::string variantTable(const ValidationPage& page) {
  std::string html =
      "<h2>Variants</h2>\n<table id=\"variants\">\n<thead>" +
      headerRow({"variant", "what it computes", "equations", "expected", "why", "status",
                 "max abs error", "RMSE", "PSNR dB", "pixels over tolerance", "geometric ties"}) +
      "</thead>\n<tbody>\n";
  for (const ShadingVariantInfo& info : page.registry->all()) html += variantRow(page, info);
  return html + "</tbody>\n</table>\n<p>Geometric ties are pixels left out of the comparison: " +
         "a sample saw another instance, triangle or set of lights in the baked scene than in " +
         "the instanced one, or grazed a surface, so float rounding of the geometry, not the " +
         "shading, decides it.</p>\n";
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
         "<img src=\"" +
         images.colourBar + "\" width=\"" + std::to_string(images.colourBarWidth) + "\" height=\"" +
         std::to_string(images.colourBarHeight) + "\" alt=\"colour bar\">\n<div class=\"bar\">" +
         ticks +
         "</div>\n<p>absolute error (linear RGB) &nbsp; <span class=\"swatch\" "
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
  html += "<style>.reference-copy{background-image:url(" + images.reference +
          ");aspect-ratio:" + std::to_string(images.width) + "/" + std::to_string(images.height) +
          "}</style>\n";
  html += "<div class=\"row\">" +
          figure(images.reference, images.width, images.height, r.reference + " (reference)") +
          "</div>\n";
  for (std::size_t v = 0; v < r.variants.size(); ++v) {
    const VariantComparison& c = r.variants[v];
    html += "<h3><code>" + escaped(c.name) + "</code> &mdash; <span class=\"" + toString(c.status) +
            "\">" + toString(c.status) + "</span></h3>\n<p>" + escaped(c.reason) +
            ".</p>\n<div class=\"row\">";
    html +=
        "<figure><div class=\"reference-copy\" role=\"img\" aria-label=\"reference\"></div>"
        "<figcaption>" +
        escaped(r.reference) + " (reference)</figcaption></figure>";
    html += figure(images.variants[v], images.width, images.height, c.name);
    html += figure(images.heatMaps[v], images.width, images.height,
                   c.name + ": difference to " + r.reference);
    html += "</div>\n";
  }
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

std::string instanceRow(const Scene& scene, std::size_t i, bool highlight) {
  const Instance& instance = scene.instances[i];
  const TransformClass c = classify(instance.worldFromObject.A);
  return std::string(highlight ? "<tr class=\"differs\">" : "<tr>") +
         cell(escaped(scene.describeInstance(i))) +
         cell(escaped(scene.prototypes[instance.prototype].name)) +
         cell(std::string(toString(c.metric))) + cell(c.mirror ? "yes" : "no") +
         cell(number(conditionNumber(instance.worldFromObject.A), "%.4g"), true) + "</tr>\n";
}

std::string instanceTable(const ValidationPage& page) {
  const Scene& scene = *page.scene;
  const bool mark = anyMeasured(*page.report);
  std::string html = "<h2>Instances</h2>\n";
  if (mark)
    html +=
        "<p>Highlighted: the anisotropic instances, where the variants that are exact only "
        "for similarities differ.</p>\n";
  html += "<table id=\"instances\">\n" +
          headerRow({"instance", "mesh", "class", "mirror", "condition number"});
  for (std::size_t i = 0; i < scene.instances.size() && i < kMaxInstanceRows; ++i)
    html += instanceRow(scene, i,
                        mark && !classify(scene.instances[i].worldFromObject.A).isSimilarity());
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
         escaped(sceneName(*page.report)) + "</title>\n" + kStyle + "</head>\n<body>\n" +
         header(page) + verdict(*page.report) + transformClasses(page) + variantTable(page) +
         pictures(page, images) + culling(page) + instanceTable(page) + "</body>\n</html>\n";
}

}  // namespace covariant
