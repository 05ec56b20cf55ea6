// CSV and markdown for `motiongraph sweep` (see sweep_tables.h).
#include "server/cli/sweep_tables.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/synthesis/outcome.h"

namespace motiongraph::cli {
namespace {

// RFC 4180: a field with a comma, quote or line end is quoted, quotes
// doubled.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string CsvHeader() {
  return "table,graph,path,parameter,value,total_path_error_m2,"
         "path_error_per_frame_m2,rms_m,cross_track_rms_m,"
         "footslide_per_transition_frame_m,cpu_s,cpu_per_motion_s,frames,"
         "transitions_used,graph_transitions,halted,guard_fired,overshoot,"
         "failed\n";
}

std::string Csv(const Row& r) {
  const SynthesisMetrics& m = r.m;
  return absl::StrFormat(
      "%s,%s,%s,%s,%s,%.6g,%.6g,%.5f,%.5f,%.6f,%.4f,%.6g,%d,%d,%d,%d,%d,%d,%"
      "d\n",
      CsvField(r.table), CsvField(r.graph), CsvField(r.path),
      CsvField(r.parameter), CsvField(r.value), m.total_path_error_m2,
      m.mean_path_error_m2, m.rms_deviation_m, m.rms_cross_track_m,
      m.avg_footslide_per_transition_frame_m, m.cpu_s, m.cpu_s_per_motion_s,
      m.frames, m.transitions_used, r.transitions, m.halted ? 1 : 0,
      m.guard_fired ? 1 : 0, m.overshoot ? 1 : 0, r.failed ? 1 : 0);
}

// Table 8: RMS deviation (cm) per circle radius (rows) and configuration
// (columns), then each column's mean, worst and footslide.
std::string RadiusMarkdown(const std::vector<std::string>& columns,
                           const std::vector<double>& radii,
                           const std::vector<std::vector<Row>>& cells) {
  std::string out =
      "### Table 8 — circle radius (ours; walking clips, RMS deviation in "
      "cm)\n\n| Radius |";
  for (const std::string& c : columns) absl::StrAppend(&out, " ", c, " |");
  out += "\n|---|";
  for (std::size_t c = 0; c < columns.size(); ++c) out += "---:|";
  out += "\n";
  for (std::size_t i = 0; i < radii.size(); ++i) {
    absl::StrAppendFormat(&out, "| %.2f m |", radii[i]);
    for (const auto& column : cells) {
      const SynthesisMetrics& m = column[i].m;
      if (column[i].failed) {
        out += " failed |";
        continue;
      }
      absl::StrAppendFormat(&out, " %.2f%s |", 100 * m.rms_deviation_m,
                            m.halted      ? ""
                            : m.overshoot ? " (circled the end)"
                                          : " (no halt)");
    }
    out += "\n";
  }
  // Each column's summary over the runs that succeeded.
  auto summary = [&](const char* name, int decimals, auto value, bool worst) {
    absl::StrAppend(&out, "| ", name, " |");
    for (const auto& column : cells) {
      double acc = 0;
      int n = 0;
      for (const Row& r : column) {
        if (r.failed) continue;
        acc = worst ? std::max(acc, value(r.m)) : acc + value(r.m);
        ++n;
      }
      if (n == 0) {
        out += " – |";
        continue;
      }
      absl::StrAppendFormat(&out, " %.*f |", decimals, worst ? acc : acc / n);
    }
    out += "\n";
  };
  summary(
      "mean", 2,
      [](const SynthesisMetrics& m) { return 100 * m.rms_deviation_m; }, false);
  summary(
      "worst", 2,
      [](const SynthesisMetrics& m) { return 100 * m.rms_deviation_m; }, true);
  summary(
      "footslide per transition frame (m)", 4,
      [](const SynthesisMetrics& m) {
        return m.avg_footslide_per_transition_frame_m;
      },
      false);
  summary(
      "CPU per s of motion (ms)", 1,
      [](const SynthesisMetrics& m) { return 1000 * m.cpu_s_per_motion_s; },
      false);
  return out + "\n";
}

std::string Markdown(const std::string& title, const std::string& column,
                     const std::vector<Row>& rows) {
  std::string out = absl::StrCat(
      "### ", title, "\n\n| ", column,
      " | Total Path Error (m²) | Path Error per Frame (m²) | RMS (m) | "
      "Cross-track RMS (m) | Footslide per Transition Frame (m) | "
      "CPU (s) | CPU per s of motion (ms) | Halted |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|:-:|\n");
  for (const Row& r : rows) {
    absl::StrAppendFormat(
        &out, "| %s | %.4g | %.4g | %.4f | %.4f | %.4f | %.3f | %.3g | %s |\n",
        r.value, r.m.total_path_error_m2, r.m.mean_path_error_m2,
        r.m.rms_deviation_m, r.m.rms_cross_track_m,
        r.m.avg_footslide_per_transition_frame_m, r.m.cpu_s,
        1000 * r.m.cpu_s_per_motion_s,
        r.m.halted      ? (r.m.guard_fired ? "yes (guard)" : "yes")
        : r.m.overshoot ? "no (circled the end)"
                        : "no");
  }
  return out + "\n";
}

std::string SuiteCsvHeader() {
  return "graph,path,family,parameters,walkable,rms_m,max_deviation_m,"
         "rms_drawn_m,cross_track_rms_m,cross_track_max_m,path_miss_max_m,"
         "halted,overshoot,"
         "diverged,reanchors,guard_fired,motion_s,cpu_s,cpu_per_motion_s,"
         "first_chunk_cpu_s,first_chunk_expansions,expansions,failed,"
         "follow_tolerance_m,followed\n";
}

std::string SuiteCsv(const SuiteRow& r) {
  const SynthesisMetrics& m = r.m;
  return absl::StrFormat(
      "%s,%s,%s,%s,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%d,%d,%d,%d,%d,%.3f,%.4f,"
      "%.6g,"
      "%.5f,%d,%d,%d,%.3f,%d\n",
      CsvField(r.graph), CsvField(r.path), CsvField(r.family),
      CsvField(r.parameters), r.walkable ? 1 : 0, m.rms_deviation_m,
      m.max_deviation_m, r.rms_drawn_m, m.rms_cross_track_m,
      m.max_cross_track_m, m.max_path_miss_m, m.halted ? 1 : 0,
      m.overshoot ? 1 : 0, r.diverged ? 1 : 0, r.reanchors,
      m.guard_fired ? 1 : 0, m.duration_s, m.cpu_s, m.cpu_s_per_motion_s,
      m.first_chunk_cpu_s, static_cast<long long>(r.first_chunk_expansions),
      static_cast<long long>(m.expansions), r.failed ? 1 : 0,
      m.follow_tolerance_m, Followed(m.outcome) ? 1 : 0);
}

std::string SuiteMarkdown(const std::string& title,
                          const std::vector<SuiteRow>& rows) {
  std::string out = absl::StrCat(
      "### ", title,
      "\n\n| Path | Walkable | RMS (cm) | Max (cm) | RMS vs drawn (cm) | "
      "Cross-track RMS / max (cm) | End | Guard | CPU per s of motion (ms) | "
      "First chunk (ms CPU) "
      "|\n|---|:-:|---:|---:|---:|---:|:-:|:-:|---:|---:|\n");
  double walkable_sum = 0, walkable_worst = 0, max_dev = 0, cpu = 0, motion = 0,
         first = 0;
  int walkable = 0, over = 0, not_ended = 0, guards = 0, failed = 0,
      walkable_not_followed = 0;
  for (const SuiteRow& r : rows) {
    if (r.failed) {
      absl::StrAppend(&out, "| ", r.path, " | ", r.walkable ? "yes" : "no",
                      " | failed | | | | | | | |\n");
      ++failed;
      continue;
    }
    const SynthesisMetrics& m = r.m;
    const char* end = m.halted      ? "yes"
                      : m.overshoot ? "circled the end"
                      : r.diverged  ? "diverged"
                                    : "no";
    absl::StrAppendFormat(
        &out,
        "| %s | %s | %.2f | %.1f | %.2f | %.2f / %.1f | %s | %s | %.1f | %.1f "
        "|\n",
        r.path, r.walkable ? "yes" : "no", 100 * m.rms_deviation_m,
        100 * m.max_deviation_m, 100 * r.rms_drawn_m, 100 * m.rms_cross_track_m,
        100 * m.max_cross_track_m, end, m.guard_fired ? "fired" : "–",
        1000 * m.cpu_s_per_motion_s, 1000 * m.first_chunk_cpu_s);
    if (r.walkable) {
      ++walkable;
      walkable_sum += m.rms_deviation_m;
      walkable_worst = std::max(walkable_worst, m.rms_deviation_m);
      if (m.rms_deviation_m > 0.10) ++over;
      if (!Followed(m.outcome)) ++walkable_not_followed;
    }
    max_dev = std::max(max_dev, m.max_deviation_m);
    not_ended += m.halted ? 0 : 1;
    guards += m.guard_fired ? 1 : 0;
    cpu += m.cpu_s;
    motion += m.duration_s;
    first = std::max(first, m.first_chunk_cpu_s);
  }
  absl::StrAppendFormat(
      &out,
      "\nWalkable paths (%d): mean RMS %.2f cm, worst %.2f cm, %d over 10 cm, "
      "%d not followed (outcome). "
      "Largest deviation on any path %.2f m. Did not reach the end: %d; guard "
      "fired: %d; failed: %d. Search CPU %.1f ms per second of motion over "
      "the suite; largest first chunk %.1f ms.\n\n",
      walkable, walkable > 0 ? 100 * walkable_sum / walkable : 0.0,
      100 * walkable_worst, over, walkable_not_followed, max_dev, not_ended,
      guards, failed, motion > 0 ? 1000 * cpu / motion : 0.0, 1000 * first);
  return out;
}

}  // namespace motiongraph::cli
