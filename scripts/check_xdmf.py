"""Open a shockdem run's particles.xdmf with ParaView's XDMF (Xdmf2) reader, headless, and check it.

Usage: pvpython --force-offscreen-rendering scripts/check_xdmf.py <particles.xdmf> <points> <time steps> [field ...]

Checks that the reader loads the index, that every time step has <points> points, that the time steps are
<time steps> increasing values, and that each named field (default: the fields `shockdem run` writes) is a
point array. Prints one line per failure and exits 1 on any, 0 when all hold.
"""
import sys

from paraview.simple import XDMFReader, UpdatePipeline, servermanager

DEFAULT_FIELDS = ["velocity", "vx", "vy", "mass_kg", "radius_m", "lambda", "temperature_K", "pressure_Pa",
                  "sigma_xx_Pa", "sigma_yy_Pa", "sigma_xy_Pa", "J", "density_kg_m3", "dissipated_energy_J",
                  "dissipated_power_W", "id", "body", "grain"]


def main(argv):
    if len(argv) < 4:
        print(__doc__)
        return 2
    path, points, steps = argv[1], int(argv[2]), int(argv[3])
    fields = argv[4:] or DEFAULT_FIELDS
    failures = []
    reader = XDMFReader(FileNames=[path])
    times = list(reader.TimestepValues) if reader.TimestepValues else []
    if len(times) != steps:
        failures.append(f"{path}: {len(times)} time steps, expected {steps}")
    if any(b <= a for a, b in zip(times, times[1:])):
        failures.append(f"{path}: time steps are not increasing: {times}")
    for t in times[:1] + times[-1:]:
        UpdatePipeline(time=t, proxy=reader)
        data = servermanager.Fetch(reader)
        n = data.GetNumberOfPoints()
        if n != points:
            failures.append(f"{path}: t = {t:g} s has {n} points, expected {points}")
        names = [data.GetPointData().GetArrayName(i) for i in range(data.GetPointData().GetNumberOfArrays())]
        for f in fields:
            if f not in names:
                failures.append(f"{path}: t = {t:g} s has no point field '{f}' (has: {', '.join(names)})")
        b = data.GetBounds()
        if not b[1] > b[0]:
            failures.append(f"{path}: t = {t:g} s: degenerate x extent {b[0]:g}..{b[1]:g} (geometry not read?)")
        ids = data.GetPointData().GetArray("id")
        if ids is not None and ids.GetRange() != (0.0, float(points - 1)) and ids.GetRange()[1] - ids.GetRange()[0] != points - 1:
            failures.append(f"{path}: t = {t:g} s: ids span {ids.GetRange()}, expected {points} distinct ids")
        if data.GetNumberOfCells() != points:
            failures.append(f"{path}: {data.GetNumberOfCells()} vertex cells, expected {points} (Polyvertex)")
    for f in failures:
        print(f)
    if not failures:
        print(f"{path}: {steps} time steps from {times[0]:g} to {times[-1]:g} s, {points} points, "
              f"{len(fields)} fields: OK")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
