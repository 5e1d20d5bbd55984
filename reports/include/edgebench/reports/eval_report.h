// `edgebench report eval`: an HTML page of an `edgebench eval` run.
#pragma once
#include <string>

namespace edgebench {

// Reads EVAL/summary.json and EVAL/per_sample.jsonl; writes OUT/index.html: the summary table,
// a histogram per metric, and every sample worst first (by Chamfer; failures on top, with their
// reasons). Self-contained like the Table 1 page. Throws MeshError for a folder that is not an
// eval output. Preview images need the render issue; until then the page says so.
void write_eval_report(const std::string& eval_dir, const std::string& out_dir);

}  // namespace edgebench
