// Offscreen PNG charts: vtkChartXY in a vtkContextView, rendered offscreen and written by
// vtkPNGWriter. See trocar/viewer/plot.h.
#include "trocar/viewer/plot.h"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace trocar::viewer {

namespace {

struct Rgb {
  unsigned char r, g, b;
};
// Colour-blind-friendly palette (Okabe-Ito) plus greys.
const Rgb kPalette[] = {{0, 114, 178},  {213, 94, 0},  {0, 158, 115}, {204, 121, 167},
                        {230, 159, 0},  {86, 180, 233}, {120, 120, 120}, {0, 0, 0}};

bool usable(double v, bool log_axis) { return std::isfinite(v) && (!log_axis || v > 0.0); }

}  // namespace

Result<void> write_plot_png(const Plot& plot, const std::string& path) {
  // data range of the usable points (for the vertical lines)
  double ymin = 1e300, ymax = -1e300;
  std::size_t usable_points = 0;
  for (const PlotSeries& s : plot.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!usable(s.x[i], plot.log_x) || !usable(s.y[i], plot.log_y)) continue;
      ymin = std::min(ymin, s.y[i]);
      ymax = std::max(ymax, s.y[i]);
      ++usable_points;
    }
  if (usable_points == 0) return make_error(path, "plot has no drawable points");

  vtkNew<vtkContextView> view;
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetSize(plot.width, plot.height);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(plot.title);
  chart->GetTitleProperties()->SetFontSize(16);
  chart->SetShowLegend(true);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  vtkAxis* ax = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* ay = chart->GetAxis(vtkAxis::LEFT);
  ax->SetTitle(plot.x_label);
  ay->SetTitle(plot.y_label);
  ax->SetLogScale(plot.log_x);
  ay->SetLogScale(plot.log_y);

  std::vector<vtkSmartPointer<vtkTable>> tables;  // kept alive until rendering
  auto add_series = [&](const std::vector<double>& xs, const std::vector<double>& ys, const std::string& name,
                        bool line, double width, const Rgb& c, bool dashed, int style) {
    vtkNew<vtkDoubleArray> xa, ya;
    xa->SetName("x");
    ya->SetName(name.c_str());
    for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
      if (!usable(xs[i], plot.log_x) || !usable(ys[i], plot.log_y)) continue;
      xa->InsertNextValue(xs[i]);
      ya->InsertNextValue(ys[i]);
    }
    if (xa->GetNumberOfTuples() == 0) return;
    auto table = vtkSmartPointer<vtkTable>::New();
    table->AddColumn(xa);
    table->AddColumn(ya);
    tables.push_back(table);
    vtkPlot* p = chart->AddPlot(line ? vtkChart::LINE : vtkChart::POINTS);
    p->SetInputData(table, 0, 1);
    p->SetColor(c.r, c.g, c.b, 255);
    p->SetWidth(static_cast<float>(width));
    // Past the seven colours, series differ by marker shape or line pattern as well.
    static const int kLineTypes[] = {vtkPen::SOLID_LINE, vtkPen::DASH_DOT_LINE, vtkPen::DOT_LINE};
    static const int kMarkers[] = {vtkPlotPoints::CIRCLE, vtkPlotPoints::SQUARE,
                                   vtkPlotPoints::DIAMOND, vtkPlotPoints::CROSS};
    if (dashed)
      p->GetPen()->SetLineType(vtkPen::DASH_LINE);
    else if (line)
      p->GetPen()->SetLineType(kLineTypes[style % 3]);
    if (!line) {
      if (auto* pts = vtkPlotPoints::SafeDownCast(p)) {
        pts->SetMarkerStyle(kMarkers[style % 4]);
        pts->SetMarkerSize(static_cast<float>(4.0 * width));
      }
    }
  };
  std::size_t k = 0;
  for (const PlotSeries& s : plot.series) {
    add_series(s.x, s.y, s.name, s.line, s.width, kPalette[k % 7], false, static_cast<int>(k / 7));
    ++k;
  }
  for (const auto& [x, name] : plot.vertical_lines) {
    const double lo = plot.log_y ? ymin / 1.5 : ymin - 0.05 * (ymax - ymin);
    const double hi = plot.log_y ? ymax * 1.5 : ymax + 0.05 * (ymax - ymin);
    add_series({x, x}, {lo, hi}, name, true, 2.0, kPalette[7], true, 0);
  }
  view->GetRenderWindow()->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(view->GetRenderWindow());
  grab->ReadFrontBufferOff();
  grab->Update();
  {
    std::ofstream probe(path, std::ios::binary);
    if (!probe) return make_error(path, "cannot open the PNG file for writing");
  }
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  std::ifstream check(path, std::ios::binary | std::ios::ate);
  if (!check || check.tellg() <= 0) return make_error(path, "PNG was not written");
  return {};
}

}  // namespace trocar::viewer
