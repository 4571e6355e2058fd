#pragma once
// The self-contained HTML page of `corridor report`: one file with inline CSS
// and inline SVG plots, no script and no external reference, so that it opens
// offline and can be mailed or attached to a review. Every number printed in
// the page comes from the Report (and so is in report.json).

#include <string>

#include "reports/plots.h"
#include "reports/report.h"

namespace corridor::reports {

std::string RenderHtml(const Report& report, const PlotSet& plots);

// Escapes &, <, >, " and ' for HTML text and attribute values.
std::string HtmlEscape(const std::string& text);

}  // namespace corridor::reports
