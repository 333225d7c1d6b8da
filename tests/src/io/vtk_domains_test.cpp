// Tests of the VTK writer (src/io/vtk_domains.h): files read back by VTK's own XML readers.
#include <catch2/catch.hpp>

#include <vtkCellData.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkXMLMultiBlockDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <filesystem>
#include <numeric>
#include <unistd.h>

#include "io/vtk_domains.h"
#include "vkd/case.h"
#include "vkd/exact_cells.h"
#include "vkd/exact_domains.h"

using namespace vkd;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("vkd_vtk_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

vtkSmartPointer<vtkPolyData> read(const fs::path& p) {
  auto r = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  r->SetFileName(p.string().c_str());
  r->Update();
  REQUIRE(r->GetErrorCode() == 0);
  vtkSmartPointer<vtkPolyData> pd = r->GetOutput();
  REQUIRE(pd != nullptr);
  return pd;
}

double array_sum(vtkDataArray* a) {
  std::vector<double> v(std::size_t(a->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) v[std::size_t(i)] = a->GetTuple1(i);
  std::sort(v.begin(), v.end(), [](double x, double y) { return std::fabs(x) < std::fabs(y); });
  return std::accumulate(v.begin(), v.end(), 0.0);
}

struct Fixture {
  Case c = load_case(std::string(VKD_SOURCE_DIR) + "/cases/occlusion/case.json");
  ExactReference ref{c.scene};
  ExactQueryResult query(std::size_t qi) {
    ExactOptions o;
    o.keep_pieces = true;
    o.hidden = true;
    const Query& q = c.queries[qi];
    return ref.query(c.kernel, q.x, c.observer, q.ancestors, q.photons, o);
  }
};

}  // namespace

TEST_CASE("domain .vtp: Float64 points, one cell per exact cell, exact values per cell", "[io][vtk]") {
  Fixture f;
  fs::path dir = temp_dir("domain");
  for (std::size_t qi = 0; qi < f.c.queries.size(); ++qi) {
    ExactQueryResult r = f.query(qi);
    std::vector<std::pair<std::string, Domain*>> ds = {{"clipped", &r.full}, {"observer", &*r.observer},
                                                       {"hidden", &*r.hidden}};
    for (std::size_t j = 0; j < r.ancestors.size(); ++j) ds.push_back({"ancestor-" + std::to_string(j), &r.ancestors[j]});
    for (auto& [name, d] : ds) {
      INFO("query " << qi << " " << name);
      split_cells(*d, f.c.kernel, f.c.queries[qi].x);
      fs::path p = dir / (name + std::to_string(qi) + ".vtp");
      write_domain_vtp(p.string(), *d, f.c.kernel, f.c.queries[qi].x);
      auto pd = read(p);
      std::size_t cells = 0;
      for (const auto& piece : d->pieces) cells += piece.cells.size();
      CHECK(std::size_t(pd->GetNumberOfCells()) == cells);
      CHECK(std::size_t(pd->GetNumberOfPolys()) == cells);
      REQUIRE(pd->GetPoints() != nullptr);
      CHECK(pd->GetPoints()->GetDataType() == VTK_DOUBLE);
      vtkDataArray* ki = pd->GetCellData()->GetArray("kernel_integral");
      vtkDataArray* ar = pd->GetCellData()->GetArray("area");
      vtkDataArray* tid = pd->GetCellData()->GetArray("triangle_id");
      REQUIRE(ki != nullptr);
      REQUIRE(ar != nullptr);
      REQUIRE(tid != nullptr);
      REQUIRE(pd->GetPointData()->GetArray("kernel") != nullptr);
      CHECK(ki->GetDataType() == VTK_DOUBLE);
      // Each cell value is its exact value correctly rounded, in order; their sum is the factor
      // up to the rounding of the cells (n ulps).
      vtkIdType i = 0;
      for (const auto& piece : d->pieces)
        for (const auto& cell : piece.cells) {
          CHECK(ki->GetTuple1(i) == cell.kernel_integral.to_double());
          CHECK(ar->GetTuple1(i) == cell.area.to_double());
          CHECK(std::size_t(tid->GetTuple1(i)) == piece.triangle);
          ++i;
        }
      const double F = d->factor.to_double(), A = d->area.to_double();
      CHECK(std::fabs(array_sum(ki) - F) <= 4e-16 * double(cells) * F);
      CHECK(std::fabs(array_sum(ar) - A) <= 4e-16 * double(cells) * A);
      REQUIRE(pd->GetFieldData()->GetArray("factor") != nullptr);
      CHECK(pd->GetFieldData()->GetArray("factor")->GetTuple1(0) == F);
    }
  }
  fs::remove_all(dir);
}

TEST_CASE("domain .vtp: the kernel point data is K at each vertex", "[io][vtk]") {
  Fixture f;
  fs::path dir = temp_dir("kernel");
  ExactQueryResult r = f.query(0);
  split_cells(*r.observer, f.c.kernel, f.c.queries[0].x);
  write_domain_vtp((dir / "o.vtp").string(), *r.observer, f.c.kernel, f.c.queries[0].x);
  auto pd = read(dir / "o.vtp");
  vtkDataArray* k = pd->GetPointData()->GetArray("kernel");
  REQUIRE(k != nullptr);
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
    double p[3];
    pd->GetPoint(i, p);
    // K = (27/64) prod (1 - u^2), by hand: x = 0, h = 1/2
    double want = 27.0 / 64.0;
    for (int m = 0; m < 3; ++m) want *= 1 - (2 * p[m]) * (2 * p[m]);
    CHECK(k->GetTuple1(i) == Approx(want).margin(1e-15));
  }
  fs::remove_all(dir);
}

TEST_CASE("a piece not split into cells is refused", "[io][vtk]") {
  Fixture f;
  ExactQueryResult r = f.query(0);
  fs::path dir = temp_dir("unsplit");
  CHECK_THROWS_AS(write_domain_vtp((dir / "o.vtp").string(), *r.observer, f.c.kernel, f.c.queries[0].x), std::logic_error);
  CHECK(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST_CASE("box, points, scene and multiblock files read back", "[io][vtk]") {
  Fixture f;
  fs::path dir = temp_dir("files");
  const Vec3 x = f.c.queries[0].x;
  write_box_vtp((dir / "box.vtp").string(), f.c.kernel, x);
  auto box = read(dir / "box.vtp");
  CHECK(box->GetNumberOfPolys() == 6);
  CHECK(box->GetNumberOfPoints() == 8);
  double b[6];
  box->GetBounds(b);
  CHECK(b[0] == -0.5);
  CHECK(b[5] == 0.5);

  std::vector<LabelledPoint> pts = {{"x", 0, x}, {"observer", 1, *f.c.observer}, {"ancestor-0", 2, *f.c.observer}};
  write_points_vtp((dir / "points.vtp").string(), pts, f.c.kernel, x);
  auto pp = read(dir / "points.vtp");
  CHECK(pp->GetNumberOfVerts() == 3);
  auto* role = vtkStringArray::SafeDownCast(pp->GetPointData()->GetAbstractArray("role"));
  auto* label = vtkStringArray::SafeDownCast(pp->GetPointData()->GetAbstractArray("label"));
  REQUIRE(role != nullptr);
  REQUIRE(label != nullptr);
  CHECK(role->GetValue(1) == "observer");
  CHECK(label->GetValue(1) == "observer = ancestor-0");  // coincident points share one label
  CHECK(label->GetValue(2) == "");

  write_scene_vtp((dir / "scene.vtp").string(), f.c.scene);
  auto sc = read(dir / "scene.vtp");
  CHECK(std::size_t(sc->GetNumberOfPolys()) == f.c.scene.triangles.size());
  CHECK(sc->GetPoints()->GetDataType() == VTK_DOUBLE);

  write_multiblock_vtm((dir / "q.vtm").string(), {{"box", "box.vtp"}, {"points", "points.vtp"}, {"scene", "scene.vtp"}});
  auto mr = vtkSmartPointer<vtkXMLMultiBlockDataReader>::New();
  mr->SetFileName((dir / "q.vtm").string().c_str());
  mr->Update();
  auto* mb = vtkMultiBlockDataSet::SafeDownCast(mr->GetOutput());
  REQUIRE(mb != nullptr);
  REQUIRE(mb->GetNumberOfBlocks() == 3);
  CHECK(std::string(mb->GetMetaData(1u)->Get(vtkCompositeDataSet::NAME())) == "points");
  CHECK(vtkPolyData::SafeDownCast(mb->GetBlock(0))->GetNumberOfPolys() == 6);
  // no temporary file is left behind
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().string().find(".tmp.") == std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("writing into a missing folder throws and leaves nothing", "[io][vtk]") {
  fs::path dir = temp_dir("missing");
  KernelBox k;
  k.h = {1, 1, 1};
  CHECK_THROWS_AS(write_box_vtp((dir / "nope" / "box.vtp").string(), k, {0, 0, 0}), std::runtime_error);
  CHECK(fs::is_empty(dir));
  fs::remove_all(dir);
}
