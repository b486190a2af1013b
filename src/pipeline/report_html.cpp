// report.html: one self-contained page (styles, images, scene data and the three.js viewer all
// inline), which opens from disk without a network.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "facet/pipeline/run.hpp"
#include "run_context.hpp"
#include "viewer_scene.hpp"

namespace facet::pipeline::detail {

extern const unsigned char kViewerScript[];
extern const std::size_t kViewerScript_size;

namespace {

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Text inside <script>: "</script" (any case) would end the element early; "<\/" means the
// same inside JSON strings and JavaScript strings and regular expressions.
std::string ScriptSafe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 1)) {
    std::string next = text.substr(at + 2, 6);
    std::transform(next.begin(), next.end(), next.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (next == "script") text.replace(at, 2, "<\\/");
  }
  return text;
}

std::string Fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, v);
  return text;
}

std::string Card(const std::string& id, const std::string& label, const std::string& value) {
  return "<div class=\"card\"><div class=\"value\" id=\"" + id + "\">" + Escape(value) + "</div><div class=\"label\">" +
         Escape(label) + "</div></div>\n";
}

const char* kStyle = R"css(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0;background:#f4f5f7;color:#1d2230}
header{background:#1d2230;color:#fff;padding:18px 28px}header h1{margin:0;font-size:22px}
header .sub{color:#b8bfd0;font-size:13px;margin-top:4px}
main{padding:18px 28px;max-width:1280px}
section{background:#fff;border-radius:8px;padding:16px 20px;margin-bottom:18px;box-shadow:0 1px 3px rgba(0,0,0,.08)}
h2{font-size:17px;margin:0 0 12px}
.cards{display:flex;flex-wrap:wrap;gap:12px}.card{background:#f4f5f7;border-radius:6px;padding:10px 16px;min-width:120px}
.card .value{font-size:22px;font-weight:600}.card .label{font-size:12px;color:#5b6275}
#facet-viewer{width:100%;height:560px;background:#1d2230;border-radius:6px;overflow:hidden}
.viewer-wrap{display:flex;gap:14px}.viewer-wrap>div:first-child{flex:1}
#viewer-legend{width:230px;font-size:12px;max-height:560px;overflow:auto}
.legend-title{font-weight:600;margin-bottom:6px}.legend-row{display:flex;align-items:center;gap:6px;margin:2px 0}
.swatch{display:inline-block;width:12px;height:12px;border-radius:2px;border:1px solid #0003}
#viewer-modes{margin:8px 0;display:flex;flex-wrap:wrap;gap:8px;align-items:center;font-size:13px}
#viewer-modes button{border:1px solid #c4c9d6;background:#fff;border-radius:4px;padding:4px 10px;cursor:pointer}
#viewer-modes button.active{background:#1d2230;color:#fff}
#viewer-status{font-size:12px;color:#5b6275}
table{border-collapse:collapse;font-size:13px}td,th{padding:4px 10px;border-bottom:1px solid #e3e5ea;text-align:right}
th{background:#f4f5f7}td:first-child,th:first-child{text-align:left}
.ok{color:#1a7f37;font-weight:600}.failed{color:#c62828;font-weight:600}.skipped{color:#8a6d00;font-weight:600}
.bar{background:#4d7cfe;height:12px;border-radius:2px}.images{display:flex;flex-wrap:wrap;gap:16px}
.images figure{margin:0}.images img{image-rendering:pixelated;border-radius:4px;max-width:600px;width:100%}
figcaption{font-size:12px;color:#5b6275}pre{font-size:12px;background:#f4f5f7;padding:10px;overflow:auto;max-height:400px}
)css";

std::string StagesSection(const std::vector<StageReport>& stages) {
  double longest = 1e-9;
  for (const StageReport& s : stages) longest = std::max(longest, s.time_ms);
  std::ostringstream h;
  h << "<section><h2>Stages</h2><table id=\"stages\"><tr><th>stage</th><th>status</th><th>time [ms]</th>"
       "<th style=\"width:260px;text-align:left\">time</th><th style=\"text-align:left\">outputs</th>"
       "<th style=\"text-align:left\">note</th></tr>\n";
  for (const StageReport& s : stages) {
    const std::string status = ToString(s.status);
    h << "<tr data-stage=\"" << Escape(s.name) << "\" data-status=\"" << status << "\"><td>" << Escape(s.name)
      << "</td><td class=\"" << status << "\">" << status << "</td><td>" << Fixed(s.time_ms, 1)
      << "</td><td style=\"text-align:left\"><div class=\"bar\" style=\"width:"
      << Fixed(std::max(1.0, 250.0 * s.time_ms / longest), 0) << "px\"></div></td><td style=\"text-align:left\">";
    for (const std::string& f : s.outputs) h << "<a href=\"" << Escape(f) << "\">" << Escape(f) << "</a> ";
    h << "</td><td style=\"text-align:left\">" << Escape(s.message) << "</td></tr>\n";
  }
  h << "</table></section>\n";
  return h.str();
}

std::string PlanesSection(const RunContext& ctx) {
  if (!ctx.planes) return "";
  std::map<std::uint32_t, double> area;
  if (ctx.model)
    for (const polygon::PlanarPolygon& p : ctx.model->polygons) area[p.plane_id] += polygon::Area(p.polygon);
  std::ostringstream h;
  const auto& planes = ctx.planes->segmentation.planes;
  h << "<section><h2>Planes</h2><table id=\"planes\"><tr><th>plane</th><th>normal</th><th>d [m]</th>"
       "<th>points</th><th>rms [mm]</th><th>outline area [m²]</th><th>label</th></tr>\n";
  for (std::size_t k = 0; k < planes.size(); ++k) {
    const SegmentedPlane& p = planes[k];
    const auto id = static_cast<std::uint32_t>(k + 1);
    h << "<tr><td><span class=\"swatch\" style=\"background:" << LabelHex(id) << "\"></span> " << id << "</td><td>("
      << Fixed(p.plane.normal.x(), 3) << ", " << Fixed(p.plane.normal.y(), 3) << ", " << Fixed(p.plane.normal.z(), 3)
      << ")</td><td>" << Fixed(p.plane.d, 3) << "</td><td>" << p.point_count << "</td><td>"
      << Fixed(1000.0 * std::sqrt(p.mse), 2) << "</td><td>"
      << (area.contains(id) ? Fixed(area[id], 3) : std::string("–")) << "</td><td>"
      << (ctx.knowledge && k < ctx.plane_labels.size() ? Escape(ctx.knowledge->LabelName(ctx.plane_labels[k])) : "–")
      << "</td></tr>\n";
  }
  h << "</table><p>" << ctx.planes->segmentation.unexplained_count << " unexplained points; method "
    << ToString(ctx.config->planes.method) << ", " << Fixed(ctx.planes->time_ms, 2) << " ms.</p></section>\n";
  return h.str();
}

std::string EvaluationSection(const RunContext& ctx) {
  if (!ctx.segcomp) return "";
  const evaluation::SegCompResult& r = *ctx.segcomp;
  std::ostringstream h;
  h << "<section><h2>Against the ground truth (SegComp, Hoover et al. 1996, T = " << Fixed(r.tolerance, 2)
    << ")</h2><table id=\"segcomp\"><tr><th>truth regions</th><th>correct</th><th>over-segmented</th>"
       "<th>under-segmented</th><th>missed</th><th>noise</th><th>angle error [deg]</th></tr><tr><td>"
    << r.truth_regions << "</td><td>" << r.correct << "</td><td>" << r.over_segmented << "</td><td>"
    << r.under_segmented << "</td><td>" << r.missed << "</td><td>" << r.noise << "</td><td>"
    << (r.angle_error_mean_deg ? Fixed(*r.angle_error_mean_deg, 2) : std::string("–"))
    << "</td></tr></table></section>\n";
  return h.str();
}

std::string RegistrationSection(const RunContext& ctx) {
  if (ctx.registrations.empty()) return "";
  std::ostringstream h;
  h << "<section><h2>Registration (frame to frame)</h2><table id=\"registration\"><tr><th>pair</th><th>status</th>"
       "<th>rmse [mm]</th><th>overlap</th><th>iterations</th><th>error vs poses.txt [mm, deg]</th></tr>\n";
  for (const PairRegistration& p : ctx.registrations) {
    h << "<tr><td>" << p.source << " → " << p.target << "</td><td>" << Escape(p.status) << "</td><td>"
      << Fixed(1000.0 * p.rmse_m, 2) << "</td><td>" << Fixed(p.overlap, 3) << "</td><td>" << p.iterations
      << "</td><td>";
    if (p.translation_error_m) h << Fixed(1000.0 * *p.translation_error_m, 1) << ", " << Fixed(*p.rotation_error_deg, 3);
    h << "</td></tr>\n";
  }
  h << "</table></section>\n";
  return h.str();
}

std::string ImagesSection(const RunContext& ctx) {
  if (ctx.images.empty()) return "";
  std::ostringstream h;
  h << "<section><h2>Images</h2><div class=\"images\">\n";
  for (const ReportImage& i : ctx.images)
    h << "<figure><img alt=\"" << Escape(i.title) << "\" src=\"data:image/png;base64," << Base64(i.png)
      << "\"><figcaption>" << Escape(i.title) << " (" << Escape(i.file) << ")</figcaption></figure>\n";
  h << "</div></section>\n";
  return h.str();
}

}  // namespace

void RunReportStage(RunContext& ctx, const std::vector<StageReport>& stages, StageReport& report) {
  const bool viewer = kViewerScript_size > 0;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       "<meta name=\"viewport\" content=\"width=device-width,initial-scale=1\"><title>Facet report — "
    << Escape(ctx.input.filename().string()) << "</title><style>" << kStyle << "</style></head><body>\n"
    << "<header><h1>Facet report</h1><div class=\"sub\">" << Escape(ctx.input.string())
    << (ctx.sequence ? " (sequence of " + std::to_string(ctx.frames.size()) + " frames)" : std::string())
    << "</div></header><main>\n";
  bool all_ok = true;
  double total_ms = 0.0;
  for (const StageReport& s : stages) {
    all_ok = all_ok && s.status != StageStatus::kFailed;
    total_ms += s.time_ms;
  }
  h << "<section><h2>Summary</h2><div class=\"cards\">\n";
  h << Card("count-points", ctx.sequence ? "map points" : "points", std::to_string(ctx.cloud.CountValid()));
  h << Card("count-planes", "planes", ctx.planes ? std::to_string(ctx.planes->segmentation.planes.size()) : "–");
  h << Card("count-polygons", "polygons", ctx.model ? std::to_string(ctx.model->statistics.polygons) : "–");
  h << Card("count-triangles", "triangles", ctx.model ? std::to_string(ctx.model->statistics.triangles) : "–");
  if (ctx.model) {
    h << Card("compression-rate", "compression rate (1 − 3·triangles/points)", Fixed(ctx.model->statistics.compression_rate, 3));
    h << Card("rms-error", "model rms error [mm]", Fixed(1000.0 * ctx.model->statistics.rms_distance_m, 2));
  }
  if (ctx.knowledge && ctx.labelling && !ctx.labelling->labellings.empty())
    h << Card("count-labelled", "planes labelled (not " + ctx.knowledge->wildcard + ")",
              std::to_string(ctx.plane_labels.size() - ctx.labelling->labellings.front().wildcards));
  if (ctx.refinement)
    h << Card("refined-violation", "worst constraint after refinement [deg]",
              Fixed(ctx.refinement->max_violation_after_deg, 3));
  if (ctx.segcomp)
    h << Card("count-correct", "correct detections / truth planes",
              std::to_string(ctx.segcomp->correct) + " / " + std::to_string(ctx.segcomp->truth_regions));
  h << Card("total-time", "total time [ms]", Fixed(total_ms, 0));
  h << Card("run-status", "run", all_ok ? "ok" : "stage failed");
  h << "</div></section>\n";

  h << "<section><h2>3D view</h2><div id=\"viewer-modes\"></div><div class=\"viewer-wrap\"><div>"
       "<div id=\"facet-viewer\"></div><div id=\"viewer-status\">"
    << (viewer ? "loading the 3D viewer…" : "the 3D viewer was not built into this facet (FACET_BUILD_VIEWER=OFF)")
    << "</div></div><div id=\"viewer-legend\"></div></div></section>\n";
  h << StagesSection(stages) << EvaluationSection(ctx) << PlanesSection(ctx) << RegistrationSection(ctx)
    << ImagesSection(ctx);
  h << "<section><h2>Configuration</h2><details><summary>the configuration of this run (JSON; give it to "
       "<code>facet run --config</code>)</summary><pre>"
    << Escape(RunConfigToJson(*ctx.config).dump(2)) << "</pre></details></section>\n";
  h << "</main>\n<script id=\"facet-scene\" type=\"application/json\">"
    << ScriptSafe(BuildViewerScene(ctx, ctx.config->report.max_viewer_points).dump()) << "</script>\n";
  if (viewer) {
    const std::string script(reinterpret_cast<const char*>(kViewerScript), kViewerScript_size);
    h << "<script>" << ScriptSafe(script) << "</script>\n";
  } else {
    h << "<script>document.body.dataset.viewer='absent';</script>\n";
  }
  h << "</body></html>\n";
  WriteOutput(ctx, report, "report.html", h.str());
  report.summary = {{"viewer", viewer}, {"bytes", h.str().size()}};
}

}  // namespace facet::pipeline::detail
