#pragma once
// Present mode (F5, View ▸ Present): for a lecture hall, the side panel goes and the scene shares
// the window with the learning plots — the feature-space picture over the convergence curve —
// beside it, under a strip of the learner's controls (Run or Next step, Step, Pause, Auto-play,
// the pace, the timeline). Everything is sized from the font, so Ctrl+= / Ctrl+- refit it.
// ImGui calls only, UI thread.

#include "gui/views/learning_plots.h"
#include "gui/views/view.h"

namespace apprentice::gui {

/// The plot column of Present mode; keeps its plots' options between frames.
class PresentPlots {
 public:
  /// Fills the current window's content region.
  void Show(ViewContext& ctx);
  /// The plots the last Show drew (the feature space, the convergence curve), each clipped to the
  /// column's visible part (it scrolls where their least heights do not fit); empty without plots.
  const std::vector<ScreenRect>& plot_rects() const { return plot_rects_; }

 private:
  std::vector<ScreenRect> plot_rects_;
  FeatureSpaceOptions features_{.controls = false};  // the canvas, not the option rows, at projector size
  ConvergenceOptions convergence_{.controls = false};
};

}  // namespace apprentice::gui
