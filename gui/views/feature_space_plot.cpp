// The feature-space plot (learning_plots.h): μ_E, each μ_i, the μ̄ trail, the hull and the margin,
// in two chosen features or the first two principal components.

#include "gui/views/learning_plots.h"

#include "gui/views/plot_canvas.h"

namespace apprentice::gui {

using namespace plot_canvas;

// ============================== feature space ==============================

void FeatureSpacePlot(const char* id, const std::vector<std::string>& feature_names,
                      const Eigen::VectorXd& mu_expert, const RecordList& history, int selected,
                      FeatureSpaceOptions& options, float height) {
  namespace pm = plot;
  const int k = static_cast<int>(mu_expert.size());
  const float font = ImGui::GetFontSize();
  ImGui::PushID(id);
  const float top = ImGui::GetCursorScreenPos().y;

  // option row: PCA, the two features, the layers
  std::vector<std::string> names = feature_names;
  for (int i = static_cast<int>(names.size()); i < k; ++i) names.push_back("feature " + std::to_string(i));
  if (k >= 2) {
    options.feature_x = std::clamp(options.feature_x, 0, k - 1);
    options.feature_y = std::clamp(options.feature_y, 0, k - 1);
  }
  if (options.controls) {
  ImGui::Checkbox("PCA", &options.pca);
  const float combo_w = font * 7.0f;
  ImGui::BeginDisabled(options.pca || k < 2);
  SameLineIfFits(ImGui::CalcTextSize("x").x + combo_w + ImGui::GetStyle().ItemInnerSpacing.x);
  ImGui::TextUnformatted("x");
  ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);
  FeatureCombo("##feature_x", names, &options.feature_x, combo_w);
  SameLineIfFits(ImGui::CalcTextSize("y").x + combo_w + ImGui::GetStyle().ItemInnerSpacing.x);
  ImGui::TextUnformatted("y");
  ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);
  FeatureCombo("##feature_y", names, &options.feature_y, combo_w);
  ImGui::EndDisabled();
  SameLineIfFits(CheckboxWidth("hull"));
  ImGui::Checkbox("hull", &options.hull);
  SameLineIfFits(CheckboxWidth("trail"));
  ImGui::Checkbox("trail", &options.trail);
  SameLineIfFits(CheckboxWidth("margin"));
  ImGui::Checkbox("margin", &options.margin);
  }

  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  const float canvas_h = std::max(height - (origin.y - top), font * (options.controls ? 12.0f : 6.0f));
  ImGui::Dummy(ImVec2(width, canvas_h));
  const bool hovered = ImGui::IsItemHovered();
  ImGui::PopID();
  if (width < 120.0f) return;

  ImDrawList* dl = ImGui::GetWindowDrawList();
  const Palette pal = CurrentPalette();
  if (k == 0) {
    dl->AddText(ImVec2(origin.x + 4, origin.y + 4), pal.caption, "feature space: no features");
    return;
  }
  const bool pca = options.pca || k < 2;
  const int fx = k >= 2 ? options.feature_x : 0, fy = k >= 2 ? options.feature_y : 0;

  // the records shown (a timeline replays the picture) and every μ of the run (fixes the view)
  const int n_all = static_cast<int>(history.size());
  const int last = selected < 0 ? n_all - 1 : std::min(selected, n_all - 1);
  const auto usable = [&](const Eigen::VectorXd& v) { return v.size() == k && v.allFinite(); };
  std::vector<Eigen::VectorXd> fit_points{mu_expert};
  for (const auto& r : history)
    if (r && usable(r->mu)) fit_points.push_back(r->mu);
  pm::Pca2 pca_fit;
  if (pca) pca_fit = pm::FitPca2(fit_points, mu_expert);
  const auto project = [&](const Eigen::VectorXd& v) -> Eigen::Vector2d {
    if (pca) return pca_fit.Project(v);
    return Eigen::Vector2d(v[fx], v[fy]);
  };

  // the margin's foot: the record's μ̄ (Abbeel & Ng), else the nearest point of conv{μ_0..μ_i}
  // (Wolfe's min-norm point of {μ_E − μ_j}, in full dimension)
  bool has_foot = false, foot_is_mu_bar = false;
  Eigen::VectorXd foot;
  if (last >= 0 && history[last]) {
    if (usable(history[last]->mu_bar)) {
      foot = history[last]->mu_bar, has_foot = true, foot_is_mu_bar = true;
    } else {
      std::vector<Eigen::VectorXd> mus;
      for (int i = 0; i <= last; ++i)
        if (history[i] && usable(history[i]->mu)) mus.push_back(history[i]->mu);
      if (auto nearest = pm::NearestHullPoint(mus, mu_expert); nearest.ok()) foot = *nearest, has_foot = true;
    }
  }
  const bool draw_margin = options.margin && has_foot;
  const bool any_trail = std::any_of(history.begin(), history.begin() + (last + 1),
                                     [&](const auto& r) { return r && usable(r->mu_bar); });

  // layout: legend, y label, plot, x ticks, x label, caption
  const float line = font * 1.25f;
  Legend legend{dl, origin.x + 4.0f, origin.x + width - 4.0f, origin.y + 2.0f, origin.x + 4.0f, line, false};
  const auto legend_items = [&](Legend& L) {
    L.Item(font, "μ_E expert", pal.text, [&](ImVec2 a, ImVec2 b) {
      Star(dl, ImVec2((a.x + b.x) * 0.5f, (a.y + b.y) * 0.5f), font * 0.5f, pal.expert, pal.text);
    });
    L.Item(font, "μ_i learner", pal.text, [&](ImVec2 a, ImVec2 b) {
      dl->AddCircleFilled(ImVec2((a.x + b.x) * 0.5f, (a.y + b.y) * 0.5f), 5.0f, pal.mu);
    });
    if (options.trail && any_trail)
      L.Item(font * 1.4f, "μ\xCC\x84 trail", pal.text, [&](ImVec2 a, ImVec2 b) {
        const float cy = (a.y + b.y) * 0.5f;
        dl->AddLine(ImVec2(a.x, cy), ImVec2(b.x, cy), pal.trail, 2.0f);
        dl->AddRectFilled(ImVec2(b.x - 4.0f - font * 0.35f, cy - 3.5f), ImVec2(b.x - font * 0.35f + 3.0f, cy + 3.5f), pal.trail);
      });
    if (draw_margin)
      L.Item(font * 1.2f, "margin t", pal.text, [&](ImVec2 a, ImVec2 b) {
        const float cy = (a.y + b.y) * 0.5f;
        dl->AddLine(ImVec2(a.x, cy), ImVec2(b.x, cy), pal.margin, 3.0f);
        dl->AddCircleFilled(ImVec2(b.x, cy), 4.0f, pal.margin);
      });
    if (options.hull)
      L.Item(font, "hull", pal.text, [&](ImVec2 a, ImVec2 b) {
        dl->AddRectFilled(ImVec2(a.x, a.y + 3), ImVec2(b.x, b.y - 3), pal.hull_fill);
        dl->AddRect(ImVec2(a.x, a.y + 3), ImVec2(b.x, b.y - 3), pal.hull_line, 0, 0, 1.5f);
      });
  };
  legend_items(legend);
  const float legend_h = legend.y + line - origin.y;
  legend = Legend{dl, origin.x + 4.0f, origin.x + width - 4.0f, origin.y + 2.0f, origin.x + 4.0f, line, true};

  char xlabel[160], ylabel[160];
  if (pca) {
    const Eigen::Vector2d e = pca_fit.Explained() * 100.0;
    std::snprintf(xlabel, sizeof xlabel, "PC1 (%.0f %% var)", e[0]);
    std::snprintf(ylabel, sizeof ylabel, "PC2 (%.0f %% var)", e[1]);
  } else {
    std::snprintf(xlabel, sizeof xlabel, "μ %s", Escaped(ShortLabel(names[fx])).c_str());
    std::snprintf(ylabel, sizeof ylabel, "μ %s", Escaped(ShortLabel(names[fy])).c_str());
  }

  // data range over the whole run (scrubbing the timeline keeps the view), equal aspect
  std::vector<double> xs, ys;
  const auto add_range = [&](const Eigen::VectorXd& v) {
    const Eigen::Vector2d p = project(v);
    xs.push_back(p.x()), ys.push_back(p.y());
  };
  add_range(mu_expert);
  for (const auto& r : history) {
    if (!r) continue;
    if (usable(r->mu)) add_range(r->mu);
    if (usable(r->mu_bar)) add_range(r->mu_bar);
  }
  pm::Range xr = pm::DataRange(xs), yr = pm::DataRange(ys);
  const double spread = std::max({xr.Span(), yr.Span(), 1e-3});
  xr = pm::Padded(xr, 0.08, spread * 0.5), yr = pm::Padded(yr, 0.08, spread * 0.5);

  // y tick labels decide the left margin; computed twice (the aspect fit changes the range)
  const float top_y = origin.y + legend_h + line;  // the y label sits above the plot
  const float bottom = line * 3.1f;                // x ticks, x label, caption
  const float plot_h = std::max(40.0f, canvas_h - (top_y - origin.y) - bottom);
  std::vector<double> yt;
  std::vector<std::string> yl;
  float left = 0.0f;
  for (int pass = 0; pass < 2; ++pass) {
    pm::Range y2 = yr, x2 = xr;
    pm::EqualAspect(x2, y2, width - left - 12.0f, plot_h);
    yt = pm::NiceTicks(y2, std::max(2, static_cast<int>(plot_h / (font * 2.6f))));
    const double ystep = yt.size() > 1 ? yt[1] - yt[0] : y2.Span();
    yl.clear();
    float widest = 0.0f;
    for (double v : yt) {
      yl.push_back(pm::FormatTick(v, ystep));
      widest = std::max(widest, ImGui::CalcTextSize(yl.back().c_str()).x);
    }
    left = widest + 12.0f;
  }
  const ImVec2 p0(origin.x + left, top_y), p1(origin.x + width - 12.0f, top_y + plot_h);
  pm::EqualAspect(xr, yr, p1.x - p0.x, p1.y - p0.y);
  yt = pm::NiceTicks(yr, std::max(2, static_cast<int>(plot_h / (font * 2.6f))));
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : yr.Span();
  yl.clear();
  for (double v : yt) yl.push_back(pm::FormatTick(v, ystep));
  const float xlabel_w = ImGui::CalcTextSize("-0.000").x + 16.0f;
  const std::vector<double> xt = pm::NiceTicks(xr, std::max(2, static_cast<int>((p1.x - p0.x) / (xlabel_w * 1.6f))));
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : xr.Span();
  std::vector<std::string> xl;
  for (double v : xt) xl.push_back(pm::FormatTick(v, xstep));
  const auto x_of = [&](double v) { return static_cast<float>(p0.x + (v - xr.lo) / xr.Span() * (p1.x - p0.x)); };
  const auto y_of = [&](double v) { return static_cast<float>(p1.y - (v - yr.lo) / yr.Span() * (p1.y - p0.y)); };
  const auto screen = [&](const Eigen::VectorXd& v) {
    const Eigen::Vector2d p = project(v);
    return ImVec2(x_of(p.x()), y_of(p.y()));
  };

  legend_items(legend);
  Axes(dl, pal, p0, p1, xt, xl, yt, yl, x_of, y_of);
  RichText(dl, ImVec2(origin.x + 4.0f, top_y - line), pal.text, ylabel);
  const float xw = RichWidth(xlabel);
  RichText(dl, ImVec2((p0.x + p1.x - xw) * 0.5f, p1.y + line * 1.05f), pal.text, xlabel);

  // caption: what is projected and which lengths are true
  {
    const std::string of = pca ? "2-D PCA of μ_E and all μ_i" : "features " + std::to_string(fx) + ", " +
                                                                   std::to_string(fy) + " of " + std::to_string(k);
    const std::string caption = of + "; hull = projection of conv{μ_i}; lengths in full " + std::to_string(k) + "-D";
    const std::string shorter = of + "; lengths in " + std::to_string(k) + "-D";
    const std::string& c = RichWidth(caption) <= width - 8.0f ? caption : shorter;
    RichText(dl, ImVec2(origin.x + 4.0f, p1.y + line * 2.1f), pal.caption, c);
  }

  dl->PushClipRect(p0, p1, true);
  // the hull of the shown μ_i (2-D hull of the projected points = projection of the k-D hull)
  std::vector<int> shown;  // record indices with a μ, up to `last`
  for (int i = 0; i <= last; ++i)
    if (history[i] && usable(history[i]->mu)) shown.push_back(i);
  if (options.hull && shown.size() >= 2) {
    std::vector<Eigen::Vector2d> pts;
    for (int i : shown) pts.push_back(project(history[i]->mu));
    const std::vector<int> hull = pm::ConvexHull(pts);
    std::vector<ImVec2> poly;
    for (int h : hull) poly.push_back(ImVec2(x_of(pts[h].x()), y_of(pts[h].y())));
    if (poly.size() >= 3) {
      // counter-clockwise with y up is clockwise on screen, as ImGui's filler wants
      dl->AddConvexPolyFilled(poly.data(), static_cast<int>(poly.size()), pal.hull_fill);
      dl->AddPolyline(poly.data(), static_cast<int>(poly.size()), pal.hull_line, ImDrawFlags_Closed, 1.5f);
    } else if (poly.size() == 2) {
      dl->AddLine(poly[0], poly[1], pal.hull_line, 1.5f);
    }
  }
  // the μ̄ trail
  std::vector<std::pair<int, ImVec2>> trail;
  if (options.trail)
    for (int i = 0; i <= last; ++i)
      if (history[i] && usable(history[i]->mu_bar)) trail.emplace_back(i, screen(history[i]->mu_bar));
  if (trail.size() >= 2) {
    std::vector<ImVec2> pts;
    for (const auto& [i, p] : trail) pts.push_back(p);
    dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), pal.trail, 0, 2.0f);
  }
  for (const auto& [i, p] : trail) dl->AddRectFilled(ImVec2(p.x - 3.5f, p.y - 3.5f), ImVec2(p.x + 3.5f, p.y + 3.5f), pal.trail);
  // the margin: a segment from μ_E to its foot (its length is written in a corner box below)
  const ImVec2 star = screen(mu_expert);
  const ImVec2 foot_at = draw_margin ? screen(foot) : star;
  const double margin_length = draw_margin ? (mu_expert - foot).norm() : 0.0;
  if (draw_margin) {
    dl->AddLine(star, foot_at, pal.margin, 3.0f);
    dl->AddCircleFilled(foot_at, 4.0f, pal.margin);
  }
  // μ_0..μ_i as dots, the selected one ringed, then μ_E on top
  for (int i : shown) {
    const ImVec2 p = screen(history[i]->mu);
    dl->AddCircleFilled(p, 6.0f, pal.plot_bg);
    dl->AddCircleFilled(p, 5.0f, pal.mu);
  }
  if (!shown.empty() && shown.back() == last) dl->AddCircle(screen(history[last]->mu), 10.5f, pal.text, 0, 2.5f);
  // Teach: what the selected iteration changed — the μ̄ step as an arrow, or the new μ_i ringed
  int step_from = -1;  // the previous record with a μ̄ (arrow mode)
  bool step_ring = false;
  if (last >= 0 && history[last]) {
    if (options.highlight == StepHighlight::kMuBarArrow && usable(history[last]->mu_bar)) {
      for (int i = last - 1; i >= 0 && step_from < 0; --i)
        if (history[i] && usable(history[i]->mu_bar)) step_from = i;
    } else if (options.highlight == StepHighlight::kNewMu && !shown.empty() && shown.back() == last) {
      step_ring = true;
    }
  }
  ImVec2 step_a, step_b;
  if (step_from >= 0) {
    step_a = screen(history[step_from]->mu_bar);
    step_b = screen(history[last]->mu_bar);
    const float dx = step_b.x - step_a.x, dy = step_b.y - step_a.y, len = std::hypot(dx, dy);
    if (len > 4.0f) {
      const float ux = dx / len, uy = dy / len, head = std::min(font * 0.75f, len * 0.6f);
      const ImVec2 base(step_b.x - ux * head, step_b.y - uy * head);
      dl->AddLine(step_a, base, pal.text, 5.5f);
      dl->AddLine(step_a, base, pal.trail, 3.5f);
      dl->AddTriangleFilled(step_b, ImVec2(base.x - uy * head * 0.55f, base.y + ux * head * 0.55f),
                            ImVec2(base.x + uy * head * 0.55f, base.y - ux * head * 0.55f), pal.trail);
      dl->AddTriangle(step_b, ImVec2(base.x - uy * head * 0.55f, base.y + ux * head * 0.55f),
                      ImVec2(base.x + uy * head * 0.55f, base.y - ux * head * 0.55f), pal.text, 1.0f);
    } else {
      step_from = -1;  // μ̄ did not move visibly: nothing to point at
    }
  }
  if (step_ring) dl->AddCircle(screen(history[last]->mu), 16.0f, pal.mu, 0, 3.5f);  // the learner's, not the margin's
  Star(dl, star, font * 0.6f, pal.expert, pal.text);

  // labels: the margin's length in a free corner, μ_E, then the selected, the first and the
  // latest dots; a label that would overlap another (or leave the plot) is left out
  const Box plot_box{p0.x, p0.y, p1.x, p1.y};
  std::vector<Box> taken;  // what labels must not cover: dots, squares, the star, other labels
  const auto free = [&](const Box& b) {
    return b.Inside(plot_box) && std::none_of(taken.begin(), taken.end(), [&](const Box& t) { return t.Overlaps(b); });
  };
  const auto place = [&](ImVec2 p, float r, const std::string& text, ImU32 col, bool rich) {
    const float w = rich ? RichWidth(text) : ImGui::CalcTextSize(text.c_str()).x, h = font;
    const ImVec2 offsets[] = {{r + 2, -h - 1}, {r + 2, 1}, {-r - 2 - w, -h - 1}, {-r - 2 - w, 1}, {-w * 0.5f, -r - h - 2}, {-w * 0.5f, r + 2}};
    for (const ImVec2& o : offsets) {
      const Box b{p.x + o.x, p.y + o.y, p.x + o.x + w, p.y + o.y + h};
      if (!free(b)) continue;
      taken.push_back(b);
      if (rich)
        RichText(dl, ImVec2(b.x0, b.y0), col, text);
      else
        dl->AddText(ImVec2(b.x0, b.y0), col, text.c_str());
      return true;
    }
    return false;
  };
  for (int i : shown) {
    const ImVec2 p = screen(history[i]->mu);
    taken.push_back({p.x - 6, p.y - 6, p.x + 6, p.y + 6});
  }
  for (const auto& [i, p] : trail) taken.push_back({p.x - 4, p.y - 4, p.x + 4, p.y + 4});
  taken.push_back({star.x - font * 0.6f, star.y - font * 0.6f, star.x + font * 0.6f, star.y + font * 0.6f});
  if (draw_margin) {
    // "margin 0.0123": the k-dimensional length, in the first corner free of points
    const std::string text = (foot_is_mu_bar ? "margin ‖μ_E − μ\xCC\x84‖ = " : "distance to hull = ") + FormatLength(margin_length);
    const float w = 5.0f + font * 1.2f + 6.0f + RichWidth(text) + 8.0f, h = font + 6.0f;
    const float in = 6.0f;
    const Box corners[] = {{p1.x - in - w, p0.y + in, p1.x - in, p0.y + in + h},
                           {p0.x + in, p0.y + in, p0.x + in + w, p0.y + in + h},
                           {p1.x - in - w, p1.y - in - h, p1.x - in, p1.y - in},
                           {p0.x + in, p1.y - in - h, p0.x + in + w, p1.y - in}};
    Box box = corners[0];
    for (const Box& c : corners)
      if (free(c)) {
        box = c;
        break;
      }
    dl->AddRectFilled(ImVec2(box.x0, box.y0), ImVec2(box.x1, box.y1), WithAlpha(pal.plot_bg, 235), 4.0f);
    dl->AddRect(ImVec2(box.x0, box.y0), ImVec2(box.x1, box.y1), pal.margin, 4.0f, 0, 1.5f);
    const float cy = (box.y0 + box.y1) * 0.5f;
    dl->AddLine(ImVec2(box.x0 + 5.0f, cy), ImVec2(box.x0 + 5.0f + font * 1.2f, cy), pal.margin, 3.0f);
    RichText(dl, ImVec2(box.x0 + 11.0f + font * 1.2f, box.y0 + 3.0f), pal.text, text);
    taken.push_back(box);
  }
  place(star, font * 0.6f, "μ_E", pal.text, true);
  if (step_from >= 0) {
    place(ImVec2((step_a.x + step_b.x) * 0.5f, (step_a.y + step_b.y) * 0.5f), 4.0f, "μ\xCC\x84 moved", pal.trail, true);
  } else if (step_ring) {
    const std::string it = std::to_string(history[last]->iteration);
    place(screen(history[last]->mu), 17.0f, "new μ_" + (it.size() == 1 ? it : "{" + it + "}"), pal.mu, true);
  }
  std::vector<int> order;
  if (!shown.empty()) {
    order.push_back(shown.back());
    order.push_back(shown.front());
    for (auto it = shown.rbegin(); it != shown.rend(); ++it) order.push_back(*it);
  }
  // beyond the selected and the first dot, only a dot with no neighbour within two characters gets
  // its number, and at most a handful: a crowd of numbers ("30 24 27 26 6 29") reads as none;
  // every dot's iteration is on hover
  const auto isolated = [&](int i) {
    const ImVec2 p = screen(history[i]->mu);
    for (int o : shown) {
      if (o == i) continue;
      const ImVec2 q = screen(history[o]->mu);
      if (std::hypot(p.x - q.x, p.y - q.y) < font * 2.0f) return false;
    }
    return true;
  };
  constexpr int kMaxDotLabels = 6;
  int dot_labels = 0;
  std::vector<bool> labelled(static_cast<size_t>(n_all), false);
  for (size_t j = 0; j < order.size(); ++j) {
    const int i = order[j];
    if (labelled[static_cast<size_t>(i)]) continue;
    labelled[static_cast<size_t>(i)] = true;
    if (j >= 2 && (dot_labels >= kMaxDotLabels || !isolated(i))) continue;
    ++dot_labels;
    place(screen(history[i]->mu), i == last ? 11.0f : 6.0f, std::to_string(history[i]->iteration), pal.text, false);
    // the margin's length beside its segment too, when the segment is long enough to point at
    if (j == 0 && draw_margin && std::hypot(foot_at.x - star.x, foot_at.y - star.y) > font * 3.0f)
      place(ImVec2((star.x + foot_at.x) * 0.5f, (star.y + foot_at.y) * 0.5f), 3.0f, FormatLength(margin_length),
            pal.margin, false);
  }
  dl->PopClipRect();

  // hover: the nearest dot, square or star within 12 px
  if (hovered) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    float best = 144.0f;
    int kind = -1, which = -1;  // 0 star, 1 dot, 2 trail square
    const auto consider = [&](ImVec2 p, int kd, int idx) {
      const float d2 = (p.x - m.x) * (p.x - m.x) + (p.y - m.y) * (p.y - m.y);
      if (d2 < best) best = d2, kind = kd, which = idx;
    };
    consider(star, 0, -1);
    for (int i : shown) consider(screen(history[i]->mu), 1, i);
    for (const auto& [i, p] : trail) consider(p, 2, i);
    if (kind == 0) {
      ImGui::SetTooltip("%s", VectorText("expert μ_E", mu_expert, names).c_str());
    } else if (kind == 1 || kind == 2) {
      const learners::IterationRecord& r = *history[which];
      char head[160];
      std::snprintf(head, sizeof head, "iteration %d: %s %.6g%s\n", r.iteration, r.objective_name.c_str(), r.objective,
                    r.converged ? " (converged)" : "");
      const std::string body = kind == 1 ? VectorText("μ_i", r.mu, names) + VectorText("weights w_i", r.weights, names)
                                         : VectorText("mixture point (μ-bar)", r.mu_bar, names);
      ImGui::SetTooltip("%s%s", head, body.c_str());
    }
  }
}
}  // namespace apprentice::gui
