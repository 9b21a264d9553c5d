#pragma once
// HTML reports: DIR/report/index.html, self-contained (plots as embedded PNGs), made by
// eval/report/sylva_report.py with matplotlib from a run folder or a sweep's results database.

#include <string>

namespace sylva::eval {

enum class ReportKind { kRun, kSweep };

// The script: $SYLVA_REPORT_SCRIPT when set, else the one in the source tree.
std::string ReportScript();

// Writes the report of a run folder or a sweep folder. Returns "" on success, else the script's
// one-line error (or why it could not be started).
std::string WriteReport(ReportKind kind, const std::string& dir);

}  // namespace sylva::eval
