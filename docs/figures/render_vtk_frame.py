#!/usr/bin/env python3
"""Renders one VTK record of pendular-run --vtk offscreen (Debian's python3-vtk9; under xvfb-run
where there is no display): a slab of the sample through the middle of the cell, particles as
spheres coloured by the magnitude of their net force, the menisci of the slab as tubes coloured by
their capillary force, and the periodic cell's edges.

usage: xvfb-run -a /usr/bin/python3 render_vtk_frame.py VTK_DIR INDEX OUT.png [--slab DIAMETERS]"""
import argparse
import math
import os

import vtk


def read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("vtk_dir")
    ap.add_argument("index", type=int)
    ap.add_argument("out")
    ap.add_argument("--slab", type=float, default=3.0, help="slab thickness in mean diameters (y direction)")
    a = ap.parse_args()
    name = lambda kind: os.path.join(a.vtk_dir, f"{kind}_{a.index:04d}.vtu")
    particles, menisci, cell = read(name("particles")), read(name("menisci")), read(name("cell"))
    h = particles.GetFieldData().GetArray("cell_matrix_m").GetTuple(0)
    strain = particles.GetFieldData().GetArray("strain").GetTuple1(0)
    ly = h[4]
    diam = particles.GetPointData().GetArray("diameter")
    force = particles.GetPointData().GetArray("force")
    n = particles.GetNumberOfPoints()
    dmean = sum(diam.GetTuple1(i) for i in range(n)) / n
    lo, hi = 0.5 * ly - 0.5 * a.slab * dmean, 0.5 * ly + 0.5 * a.slab * dmean

    # Particles of the slab: centre, diameter, |force|.
    pts, d, fmag = vtk.vtkPoints(), vtk.vtkDoubleArray(), vtk.vtkDoubleArray()
    d.SetName("diameter")
    fmag.SetName("force_magnitude")
    for i in range(n):
        x = particles.GetPoint(i)
        if lo <= x[1] <= hi:
            pts.InsertNextPoint(x)
            d.InsertNextValue(diam.GetTuple1(i))
            fmag.InsertNextValue(math.sqrt(sum(c * c for c in force.GetTuple3(i))) * 1e6)  # uN
    slab = vtk.vtkPolyData()
    slab.SetPoints(pts)
    slab.GetPointData().AddArray(d)
    slab.GetPointData().AddArray(fmag)
    sphere = vtk.vtkSphereSource()
    sphere.SetRadius(0.5)
    sphere.SetThetaResolution(24)
    sphere.SetPhiResolution(16)
    glyph = vtk.vtkGlyph3D()
    glyph.SetInputData(slab)
    glyph.SetSourceConnection(sphere.GetOutputPort())
    glyph.SetScaleModeToScaleByScalar()
    glyph.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, "diameter")
    glyph.SetInputArrayToProcess(3, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, "force_magnitude")
    glyph.SetColorModeToColorByScalar()
    glyph.Update()
    frange = fmag.GetRange()
    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.08, 0.0)  # pale to deep red: the menisci keep the blues
    lut.SetSaturationRange(0.05, 1.0)
    lut.SetValueRange(0.95, 0.7)
    lut.SetTableRange(frange[0], frange[1])
    lut.Build()
    pm = vtk.vtkPolyDataMapper()
    pm.SetInputConnection(glyph.GetOutputPort())
    pm.SetLookupTable(lut)
    pm.SetScalarRange(frange)
    pm.SetScalarModeToUsePointFieldData()
    pm.SelectColorArray("force_magnitude")
    pa = vtk.vtkActor()
    pa.SetMapper(pm)
    pa.GetProperty().SetOpacity(0.5)

    # Menisci whose both ends lie in the slab, as tubes.
    mp, lines, mf = vtk.vtkPoints(), vtk.vtkCellArray(), vtk.vtkDoubleArray()
    mf.SetName("capillary_force")
    cf = menisci.GetCellData().GetArray("capillary_force")
    for k in range(menisci.GetNumberOfCells()):
        p0, p1 = menisci.GetPoint(2 * k), menisci.GetPoint(2 * k + 1)
        if lo <= p0[1] <= hi and lo <= p1[1] <= hi:
            i0 = mp.InsertNextPoint(p0)
            i1 = mp.InsertNextPoint(p1)
            lines.InsertNextCell(2)
            lines.InsertCellPoint(i0)
            lines.InsertCellPoint(i1)
            mf.InsertNextValue(cf.GetTuple1(k) * 1e6)  # uN
    net = vtk.vtkPolyData()
    net.SetPoints(mp)
    net.SetLines(lines)
    net.GetCellData().SetScalars(mf)
    tube = vtk.vtkTubeFilter()
    tube.SetInputData(net)
    tube.SetRadius(0.12 * dmean)
    tube.SetNumberOfSides(12)
    mlut = vtk.vtkLookupTable()
    mlut.SetHueRange(0.58, 0.66)
    mlut.SetSaturationRange(0.5, 1.0)
    mlut.SetValueRange(1.0, 0.5)
    mr = mf.GetRange() if mf.GetNumberOfTuples() else (0, 1)
    mlut.SetTableRange(mr)
    mlut.Build()
    mm = vtk.vtkPolyDataMapper()
    mm.SetInputConnection(tube.GetOutputPort())
    mm.SetLookupTable(mlut)
    mm.SetScalarRange(mr)
    mm.SetScalarModeToUseCellData()
    ma = vtk.vtkActor()
    ma.SetMapper(mm)

    cm = vtk.vtkDataSetMapper()
    cm.SetInputData(cell)
    ca = vtk.vtkActor()
    ca.SetMapper(cm)
    ca.GetProperty().SetColor(0.2, 0.2, 0.2)
    ca.GetProperty().SetLineWidth(2)

    ren = vtk.vtkRenderer()
    ren.SetBackground(1, 1, 1)
    for actor in (pa, ma, ca):
        ren.AddActor(actor)
    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle("|F| particle (uN)")
    bar.SetNumberOfLabels(4)
    bar.SetWidth(0.09)
    bar.SetHeight(0.4)
    bar.SetPosition(0.89, 0.5)
    bar.UnconstrainedFontSizeOn()
    for t in (bar.GetTitleTextProperty(), bar.GetLabelTextProperty()):
        t.SetColor(0, 0, 0)
        t.SetFontSize(14)
    ren.AddActor2D(bar)
    mbar = vtk.vtkScalarBarActor()
    mbar.SetLookupTable(mlut)
    mbar.SetTitle("meniscus F (uN)")
    mbar.SetNumberOfLabels(3)
    mbar.SetWidth(0.09)
    mbar.SetHeight(0.35)
    mbar.SetPosition(0.89, 0.08)
    mbar.UnconstrainedFontSizeOn()
    for t in (mbar.GetTitleTextProperty(), mbar.GetLabelTextProperty()):
        t.SetColor(0, 0, 0)
        t.SetFontSize(14)
    ren.AddActor2D(mbar)
    text = vtk.vtkTextActor()
    text.SetInput(f"record {a.index}, axial strain {strain:.3f}: slab of {a.slab:g} mean diameters, "
                  f"{pts.GetNumberOfPoints()} particles, {mf.GetNumberOfTuples()} menisci")
    text.GetTextProperty().SetColor(0, 0, 0)
    text.GetTextProperty().SetFontSize(16)
    text.SetPosition(10, 10)
    ren.AddActor2D(text)

    cam = ren.GetActiveCamera()
    cx, cz = 0.5 * (h[0] + h[2]), 0.5 * (h[8] + h[6])
    cam.SetFocalPoint(cx, 0.5 * ly, cz)
    cam.SetPosition(cx, 0.5 * ly - 4 * max(h[0], h[8]), cz)
    cam.SetViewUp(0, 0, 1)
    ren.ResetCamera()
    cam.Zoom(1.25)

    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.AddRenderer(ren)
    win.SetSize(1100, 900)
    win.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.Update()
    png = vtk.vtkPNGWriter()
    png.SetFileName(a.out)
    png.SetInputConnection(grab.GetOutputPort())
    png.Write()
    print(f"{a.out}: {pts.GetNumberOfPoints()} particles, {mf.GetNumberOfTuples()} menisci in the slab")


if __name__ == "__main__":
    main()
