"""Opens the domains of one vkd query in ParaView and styles them.

Loads DIR/query-I.vtm (written by `vkd domains CASE.json --out DIR`) and shows: the kernel box
B(x) as a wireframe, the hidden pieces (clipped minus D(y, x)) grey and translucent, the visible
pieces coloured by the kernel value `kernel`, the points (x, observer, ancestors, photons) as
labelled glyphs and the scene's edges for context. The clipped domain and the ancestor domains are
loaded too (hidden; switch them on in the pipeline browser), or pick the coloured one with --show.

Headless:  xvfb-run -a pvpython tools/paraview/open_domains.py DIR/query-0.vtm --screenshot shot.png
GUI:       VKD_DOMAINS=DIR/query-0.vtm paraview --script=tools/paraview/open_domains.py
           (ParaView's --script passes no arguments: the .vtm comes from $VKD_DOMAINS)
Exit status 2 with a one-line message on bad arguments or a missing file."""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

from paraview.simple import (Calculator, ExtractBlock, GetActiveViewOrCreate, GetColorTransferFunction,
                             GetScalarBar, Hide, LoadPalette, Render, SaveScreenshot, SelectIDs,
                             SetActiveSource, Show, Subdivide, Triangulate, XMLMultiBlockDataReader,
                             servermanager)


def fail(msg):
    sys.stderr.write('open_domains.py: error: %s\n' % msg)
    sys.exit(2)


def parse(argv):
    p = argparse.ArgumentParser(description='Open and style the domains of one vkd query (.vtm).')
    p.add_argument('vtm', nargs='?', default=os.environ.get('VKD_DOMAINS'),
                   help='DIR/query-I.vtm written by vkd domains (default: $VKD_DOMAINS)')
    p.add_argument('--screenshot', help='save a PNG of the view to this file')
    p.add_argument('--show', help='the domain to colour: observer (the default; clipped when the case has '
                   'no observer), clipped or ancestor-J')
    p.add_argument('--size', default='1280x960', help='screenshot size WxH (default 1280x960)')
    p.add_argument('--camera', default='1.0,-1.6,1.1',
                   help='view direction from the box centre towards the camera, "dx,dy,dz"')
    p.add_argument('--up', default='0,0,1', help='the view-up direction "ux,uy,uz" (e.g. 0,1,0 for y-up scenes)')
    a, _ = p.parse_known_args(argv)  # the GUI may pass its own options: ignore them
    if not a.vtm:
        fail('no .vtm given (argument or $VKD_DOMAINS)')
    if not os.path.isfile(a.vtm):
        fail('%s: no such file' % a.vtm)
    try:
        a.size = [int(v) for v in a.size.lower().split('x')]
        a.camera = [float(v) for v in a.camera.split(',')]
        a.up = [float(v) for v in a.up.split(',')]
        assert len(a.size) == 2 and min(a.size) > 0 and len(a.camera) == 3 and len(a.up) == 3
    except (ValueError, AssertionError):
        fail('bad --size or --camera')
    return a


def block_names(vtm):
    """The block names of a .vtm, in file order (vkd writes one DataSet per block)."""
    try:
        root = ET.parse(vtm).getroot()
    except ET.ParseError as e:
        fail('%s: not a .vtm file (%s)' % (vtm, e))
    return [d.get('name') for d in root.iter('DataSet')]


def main(argv):
    a = parse(argv)
    names = block_names(a.vtm)
    for need in ('box', 'points'):
        if need not in names:
            fail('%s: no "%s" block: not written by vkd domains?' % (a.vtm, need))
    if a.show is None:
        a.show = 'observer' if 'observer' in names else 'clipped'
    if a.show not in names:
        fail('%s: no block "%s" (blocks: %s)' % (a.vtm, a.show, ', '.join(names)))

    reader = XMLMultiBlockDataReader(registrationName=os.path.basename(a.vtm), FileName=[a.vtm])
    LoadPalette('WhiteBackground')
    view = GetActiveViewOrCreate('RenderView')
    view.OrientationAxesVisibility = 1
    # Blocks are found by their names (labels) in ParaView's hierarchy: its node names may differ
    # (ParaView makes them valid XML names, e.g. "ancestor-0" becomes "ancestor0").
    reader.UpdatePipeline()
    tree = reader.GetDataInformation().DataInformation.GetHierarchy()
    paths = {}
    for node in tree.GetChildNodes(tree.GetRootNode(), False):
        paths[tree.GetAttributeOrDefault(node, 'label', tree.GetNodeName(node))] = tree.GetNodePath(node)
    blocks = {}
    for n in names:
        if n not in paths:
            fail('%s: ParaView does not see block "%s"' % (a.vtm, n))
        blocks[n] = ExtractBlock(registrationName=n, Input=reader, Selectors=[paths[n]])
        blocks[n].UpdatePipeline()
        if blocks[n].GetDataInformation().DataInformation.GetNumberOfDataSets() != 1:
            fail('%s: could not extract block "%s" (%s)' % (a.vtm, n, paths[n]))
        Hide(blocks[n], view)

    # The box gives x and h (B(x) = x + [-h, h]^3, up to the rounding of x +- h).
    b = blocks['box'].GetDataInformation().GetBounds()
    c = [(b[2 * m] + b[2 * m + 1]) / 2 for m in range(3)]
    h = [(b[2 * m + 1] - b[2 * m]) / 2 for m in range(3)]
    diag = max(h) * 2

    box = Show(blocks['box'], view)
    box.SetRepresentationType('Wireframe')
    box.ColorArrayName = ['POINTS', '']
    box.AmbientColor = box.DiffuseColor = [0.1, 0.1, 0.1]
    box.LineWidth = 2.0

    if 'scene' in blocks:
        sc = Show(blocks['scene'], view)
        sc.SetRepresentationType('Wireframe')
        sc.ColorArrayName = ['POINTS', '']
        sc.AmbientColor = sc.DiffuseColor = [0.55, 0.55, 0.6]
        # big scenes (e.g. Sponza) would hide everything behind their edges: fainter
        sc.Opacity = 0.6 if blocks['scene'].GetDataInformation().GetNumberOfCells() <= 5000 else 0.08

    if 'hidden' in blocks:
        hd = Show(blocks['hidden'], view)
        hd.SetRepresentationType('Surface')
        hd.ColorArrayName = ['POINTS', '']
        hd.AmbientColor = hd.DiffuseColor = [0.45, 0.45, 0.45]
        hd.Opacity = 0.45

    # Visible pieces coloured by K. The point array `kernel` is exact at the vertices, but a cell's
    # colour is interpolated linearly between them (a piece whose vertices all lie on the box has
    # K = 0 at every vertex); for display, the cells are subdivided and K is evaluated at the new
    # vertices by its formula. The files' own `kernel` array stays available for colouring.
    ncells = blocks[a.show].GetDataInformation().GetNumberOfCells()
    shown, karray = blocks[a.show], 'kernel'
    if ncells > 0:  # (an empty domain has nothing to subdivide)
        levels = 0
        while levels < 6 and ncells * 4 ** (levels + 1) <= 400000:
            levels += 1
        fine = Subdivide(registrationName=a.show + ' (subdivided)',
                         Input=Triangulate(registrationName=a.show + ' (triangulated)', Input=blocks[a.show]),
                         NumberofSubdivisions=levels)
        u = ['((coords%s-(%r))/(%r))' % ('XYZ'[m], c[m], h[m]) for m in range(3)]
        shown = Calculator(registrationName='K', Input=fine, ResultArrayName='K',
                           Function='27/64*' + '*'.join('(1-%s^2)' % v for v in u))
        karray = 'K'
    vis = Show(shown, view)
    vis.SetRepresentationType('Surface')
    vis.ColorArrayName = ['POINTS', karray]
    lut = GetColorTransferFunction(karray)
    lut.ApplyPreset('Viridis (matplotlib)', True)
    lut.AutomaticRescaleRangeMode = 'Never'
    lut.RescaleTransferFunction(0.0, 27.0 / 64.0)  # K ranges over [0, (3/4)^3]
    vis.LookupTable = lut
    vis.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = 'K on %s' % a.show
    bar.ComponentTitle = ''

    pts = Show(blocks['points'], view)
    pts.SetRepresentationType('Point Gaussian')
    pts.ShaderPreset = 'Sphere'
    pts.ColorArrayName = ['POINTS', 'role_code']
    plut = GetColorTransferFunction('role_code')
    plut.ApplyPreset('Rainbow Uniform', True)
    plut.RescaleTransferFunction(0.0, 4.0)
    plut.AutomaticRescaleRangeMode = 'Never'
    pts.LookupTable = plut
    pts.SetScalarBarVisibility(view, False)
    # Labels: select every point and label the selection with `label` (the roles at each position).
    npts = blocks['points'].GetDataInformation().GetNumberOfPoints()
    SetActiveSource(blocks['points'])
    SelectIDs(IDs=[v for i in range(npts) for v in (0, i)], FieldType='POINT', Source=blocks['points'])
    pts.SelectionPointFieldDataArrayName = 'label'
    pts.SelectionPointLabelVisibility = 1
    pts.SelectionPointLabelFontSize = 16
    pts.SelectionPointLabelColor = [0.0, 0.0, 0.0]
    pts.SelectionColor = [0.85, 0.1, 0.1]
    pts.SelectionPointSize = 9.0

    pts.GaussianRadius = 0.015 * diag  # Gaussian points are sized in scene units

    # Camera: from direction a.camera, framing the box and the points near it (within 4 box sizes).
    fb = list(b)
    src = servermanager.Fetch(blocks['points'])
    leaf = src.GetBlock(0) if src.IsA('vtkMultiBlockDataSet') else src
    for i in range(leaf.GetNumberOfPoints() if leaf else 0):
        p = leaf.GetPoint(i)
        if max(abs(p[m] - c[m]) for m in range(3)) <= 4 * diag:
            for m in range(3):
                fb[2 * m], fb[2 * m + 1] = min(fb[2 * m], p[m]), max(fb[2 * m + 1], p[m])
    d = a.camera
    fc = [(fb[2 * m] + fb[2 * m + 1]) / 2 for m in range(3)]
    view.CameraFocalPoint = fc
    view.CameraPosition = [fc[m] + d[m] for m in range(3)]
    view.CameraViewUp = a.up
    view.CameraViewAngle = 30
    view.ResetCamera(*fb)
    view.ViewSize = a.size
    Render(view)
    if a.screenshot:
        SaveScreenshot(a.screenshot, view, ImageResolution=a.size, TransparentBackground=0)
        print('open_domains.py: wrote %s' % a.screenshot)
    return 0


if __name__ == '__main__' or __name__ == '__vtkconsole__':
    main(sys.argv[1:] if len(getattr(sys, 'argv', [])) > 1 else [])
