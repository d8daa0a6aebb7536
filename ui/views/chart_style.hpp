// The inspector's charts share a dock with the viewport: small fonts keep their axes readable.
#pragma once

class QChart;

namespace fg::ui {

// Smaller title, legend and axis fonts for `chart` (call after its axes exist).
void compact_fonts(QChart* chart);

}  // namespace fg::ui
