// The VTK XML writers for vkd's domains (see vtk_domains.h). Double precision throughout: points are
// vtkPoints of VTK_DOUBLE (written as Float64), cell values are the exact values correctly rounded.
#include "io/vtk_domains.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLPolyDataWriter.h>

#include <cstdio>
#include <map>
#include <stdexcept>
#include <unistd.h>

#include "vkd/atomic_file.h"

namespace vkd {

namespace {

template <class T>
vtkSmartPointer<T> make_array(const char* name, int components = 1) {
  auto a = vtkSmartPointer<T>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  return a;
}

// Points shared by the cells of one file (identical double coordinates, one point), with the
// kernel value at each.
struct PointTable {
  vtkSmartPointer<vtkPoints> points = vtkSmartPointer<vtkPoints>::New();
  vtkSmartPointer<vtkDoubleArray> kernel = make_array<vtkDoubleArray>("kernel");
  std::map<Vec3, vtkIdType> ids;
  const KernelBox* k = nullptr;
  Vec3 x{};

  PointTable(const KernelBox* kb, const Vec3& centre) : k(kb), x(centre) { points->SetDataTypeToDouble(); }
  vtkIdType id(const Vec3& p) {
    auto it = ids.find(p);
    if (it != ids.end()) return it->second;
    vtkIdType i = points->InsertNextPoint(p[0], p[1], p[2]);
    kernel->InsertNextValue(k ? kernel_value(*k, x, p) : 0.0);
    ids.emplace(p, i);
    return i;
  }
  void attach(vtkPolyData* pd) const {
    pd->SetPoints(points);
    if (k) pd->GetPointData()->AddArray(kernel);
  }
};

// Writes through a temporary file in the same folder and a rename.
void write_polydata(const std::string& path, vtkPolyData* pd) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  register_temp(tmp);
  auto w = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  w->SetFileName(tmp.c_str());
  w->SetInputData(pd);
  w->SetHeaderTypeToUInt64();
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOn();  // base64: the file stays text (and XML)
  const int ok = w->Write();
  if (ok != 1 || w->GetErrorCode() != 0) {
    std::remove(tmp.c_str());
    unregister_temp(tmp);
    throw std::runtime_error(path + ": VTK could not write the file");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    unregister_temp(tmp);
    throw std::runtime_error(path + ": rename failed");
  }
  unregister_temp(tmp);
}

void add_field(vtkPolyData* pd, const char* name, const SqrtSum& v) {
  auto a = make_array<vtkDoubleArray>(name);
  a->InsertNextValue(v.to_double());
  pd->GetFieldData()->AddArray(a);
  auto s = make_array<vtkStringArray>((std::string(name) + "_30_digits").c_str());
  s->InsertNextValue(v.to_decimal(30));
  pd->GetFieldData()->AddArray(s);
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace

void write_domain_vtp(const std::string& path, const Domain& d, const KernelBox& k, const Vec3& x) {
  PointTable pts(&k, x);
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  auto tri = make_array<vtkTypeInt64Array>("triangle_id");
  auto piece = make_array<vtkTypeInt64Array>("piece");
  auto area = make_array<vtkDoubleArray>("area");
  auto kern = make_array<vtkDoubleArray>("kernel_integral");
  for (std::size_t i = 0; i < d.pieces.size(); ++i) {
    const DomainPiece& p = d.pieces[i];
    if (p.cells.empty() && !p.area.is_zero())
      throw std::logic_error("write_domain_vtp: a piece has not been split into cells (split_cells)");
    for (const DomainCell& c : p.cells) {
      std::vector<vtkIdType> ids;
      for (const Vec3& v : c.ring) ids.push_back(pts.id(v));
      polys->InsertNextCell(vtkIdType(ids.size()), ids.data());
      tri->InsertNextValue(vtkTypeInt64(p.triangle));
      piece->InsertNextValue(vtkTypeInt64(i));
      area->InsertNextValue(c.area.to_double());
      kern->InsertNextValue(c.kernel_integral.to_double());
    }
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pts.attach(pd);
  pd->SetPolys(polys);
  pd->GetCellData()->AddArray(tri);
  pd->GetCellData()->AddArray(piece);
  pd->GetCellData()->AddArray(area);
  pd->GetCellData()->AddArray(kern);
  pd->GetPointData()->SetActiveScalars("kernel");
  add_field(pd, "factor", d.factor);
  add_field(pd, "area", d.area);
  write_polydata(path, pd);
}

void write_box_vtp(const std::string& path, const KernelBox& k, const Vec3& x) {
  PointTable pts(&k, x);
  auto corner = [&](int a, int b, int c) {
    return pts.id({a ? x[0] + k.h[0] : x[0] - k.h[0], b ? x[1] + k.h[1] : x[1] - k.h[1],
                   c ? x[2] + k.h[2] : x[2] - k.h[2]});
  };
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  auto face = make_array<vtkIntArray>("face");
  // Faces -x, +x, -y, +y, -z, +z, each counter-clockwise seen from outside.
  const int quads[6][4][3] = {{{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}},
                              {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},
                              {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
  for (int f = 0; f < 6; ++f) {
    vtkIdType ids[4];
    for (int v = 0; v < 4; ++v) ids[v] = corner(quads[f][v][0], quads[f][v][1], quads[f][v][2]);
    polys->InsertNextCell(4, ids);
    face->InsertNextValue(f);
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pts.attach(pd);
  pd->SetPolys(polys);
  pd->GetCellData()->AddArray(face);
  write_polydata(path, pd);
}

void write_points_vtp(const std::string& path, const std::vector<LabelledPoint>& points, const KernelBox& k,
                      const Vec3& x) {
  auto p = vtkSmartPointer<vtkPoints>::New();
  p->SetDataTypeToDouble();
  auto verts = vtkSmartPointer<vtkCellArray>::New();
  auto role = make_array<vtkStringArray>("role");
  auto code = make_array<vtkIntArray>("role_code");
  auto label = make_array<vtkStringArray>("label");
  auto kern = make_array<vtkDoubleArray>("kernel");
  for (std::size_t i = 0; i < points.size(); ++i) {  // one point per entry, even when two coincide
    const LabelledPoint& lp = points[i];
    vtkIdType id = p->InsertNextPoint(lp.p[0], lp.p[1], lp.p[2]);
    verts->InsertNextCell(1, &id);
    role->InsertNextValue(lp.role);
    // label: the roles of every point at this position, on the first of them only (for display)
    std::string text;
    for (std::size_t j = 0; j < points.size(); ++j)
      if (points[j].p == lp.p) {
        if (j < i) {
          text.clear();
          break;
        }
        text += (text.empty() ? "" : " = ") + points[j].role;
      }
    label->InsertNextValue(text);
    code->InsertNextValue(lp.role_code);
    kern->InsertNextValue(kernel_value(k, x, lp.p));
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(p);
  pd->SetVerts(verts);
  pd->GetPointData()->AddArray(role);
  pd->GetPointData()->AddArray(code);
  pd->GetPointData()->AddArray(label);
  pd->GetPointData()->AddArray(kern);
  write_polydata(path, pd);
}

void write_scene_vtp(const std::string& path, const Scene& scene) {
  PointTable pts(nullptr, {0, 0, 0});
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  auto tri = make_array<vtkTypeInt64Array>("triangle_id");
  for (std::size_t t = 0; t < scene.triangles.size(); ++t) {
    vtkIdType ids[3];
    for (int v = 0; v < 3; ++v) ids[v] = pts.id(scene.triangles[t][v]);
    polys->InsertNextCell(3, ids);
    tri->InsertNextValue(vtkTypeInt64(t));
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pts.attach(pd);
  pd->SetPolys(polys);
  pd->GetCellData()->AddArray(tri);
  write_polydata(path, pd);
}

void write_multiblock_vtm(const std::string& path, const std::vector<std::pair<std::string, std::string>>& blocks) {
  std::string s =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "  <vtkMultiBlockDataSet>\n";
  for (std::size_t i = 0; i < blocks.size(); ++i)
    s += "    <DataSet index=\"" + std::to_string(i) + "\" name=\"" + xml_escape(blocks[i].first) + "\" file=\"" +
         xml_escape(blocks[i].second) + "\"/>\n";
  s += "  </vtkMultiBlockDataSet>\n</VTKFile>\n";
  write_file_atomic(path, s);
}

}  // namespace vkd
