// The learning plots' public helpers: the series colours and canvas text (learning_plots.h).

#include "gui/views/learning_plots.h"

#include "gui/views/plot_canvas.h"

namespace apprentice::gui {

using namespace plot_canvas;

unsigned int SeriesColor(int index) { return CurrentPalette().series[((index % 6) + 6) % 6]; }

float PlotText(ImDrawList* dl, ImVec2 pos, unsigned int color, const std::string& text, float size) {
  return RichText(dl, pos, color, text, size);
}

}  // namespace apprentice::gui
