"""What ParaView itself reads from vkd's VTK files (run by pvpython; used by paraview_domains_test.py).

  pvpython paraview_measure.py files DIR    for every DIR/query-I.vtm and every block it names:
                                            ParaView's IntegrateVariables area, the sum of the
                                            cell array kernel_integral as read back, the cell and
                                            point counts, the point precision; JSON on stdout.
  pvpython paraview_measure.py png FILE     the PNG's size and its number of distinct colours.
Only measures: the comparisons are made by the caller, against independent values."""
import glob
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

from paraview import servermanager
from paraview.simple import IntegrateVariables, XMLMultiBlockDataReader, XMLPolyDataReader


def leaf(data):
    """The single dataset of a (possibly composite) fetched output."""
    if data is not None and data.IsA('vtkCompositeDataSet'):
        it = data.NewIterator()
        it.InitTraversal()
        out = None if it.IsDoneWithTraversal() else it.GetCurrentDataObject()
        return out
    return data


def measure_file(path):
    reader = XMLPolyDataReader(FileName=[path])
    reader.UpdatePipeline()
    pd = leaf(servermanager.Fetch(reader))
    m = {'cells': pd.GetNumberOfCells(), 'points': pd.GetNumberOfPoints(),
         'points_float64': pd.GetPoints() is None or pd.GetPoints().GetDataType() == 11}  # VTK_DOUBLE
    ki = pd.GetCellData().GetArray('kernel_integral')
    if ki is not None:
        m['kernel_integral_sum'] = math.fsum(ki.GetValue(i) for i in range(ki.GetNumberOfTuples()))
        ar = pd.GetCellData().GetArray('area')
        m['area_array_sum'] = math.fsum(ar.GetValue(i) for i in range(ar.GetNumberOfTuples()))
    if pd.GetNumberOfPolys() > 0:
        iv = IntegrateVariables(Input=reader)
        iv.UpdatePipeline()
        res = leaf(servermanager.Fetch(iv))
        a = res.GetCellData().GetArray('Area') if res is not None else None
        m['paraview_area'] = a.GetValue(0) if a is not None else 0.0
    elif m['cells'] == 0:
        m['paraview_area'] = 0.0
    return m


def files(d):
    out = {}
    for vtm in sorted(glob.glob(os.path.join(d, 'query-*.vtm'))):
        q = os.path.splitext(os.path.basename(vtm))[0]
        entries = [(e.get('name'), e.get('file')) for e in ET.parse(vtm).getroot().iter('DataSet')]
        mb = XMLMultiBlockDataReader(FileName=[vtm])
        mb.UpdatePipeline()
        out[q] = {'vtm_blocks': mb.GetDataInformation().DataInformation.GetNumberOfDataSets(),
                  'vtm_entries': len(entries), 'blocks': {}}
        for name, f in entries:
            out[q]['blocks'][name] = measure_file(os.path.join(d, f))
    return out


def png(path):
    from vtkmodules.vtkIOImage import vtkPNGReader
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    dims = img.GetDimensions()
    sc = img.GetPointData().GetScalars()
    n = sc.GetNumberOfComponents()
    colours = set()
    for i in range(0, sc.GetNumberOfTuples(), 7):  # a sample of the pixels is plenty
        colours.add(tuple(int(sc.GetComponent(i, c)) for c in range(min(n, 3))))
    return {'width': dims[0], 'height': dims[1], 'colours': len(colours)}


if __name__ == '__main__':
    mode, arg = sys.argv[1], sys.argv[2]
    print(json.dumps(files(arg) if mode == 'files' else png(arg)))
