"""The XDMF beside a result file (DESIGN §5), so ParaView opens its field snapshots as one time
series. The same file, byte for byte, that `crater run` and `crater fetch` write (core/io/xdmf.cpp)."""
from __future__ import annotations

import os
from pathlib import Path

_CELL_SCALARS = (("part", "Int"), ("damage", "Float"), ("pressure", "Float"), ("effective_stress", "Float"),
                 ("plastic_strain", "Float"))


def _item(base, name, rows, cols, kind):
    dimensions = f"{rows} {cols}" if cols else f"{rows}"
    precision = 4 if kind == "Int" else 8
    return (f'<DataItem Dimensions="{dimensions}" NumberType="{kind}" Precision="{precision}" '
            f'Format="HDF">{base}{name}</DataItem>\n')


def write_xdmf_beside(h5_path) -> Path:
    """Writes R.xdmf beside R.h5 from its /fields; returns its path."""
    import h5py

    h5_path = Path(h5_path)
    snapshots = []
    with h5py.File(h5_path, "r") as file:
        if "fields" in file:
            for name in sorted(file["fields"].keys(), key=int):
                group = file["fields"][name]
                time = float(group.attrs.get("time", 0.0))
                nodes = group["nodes"].shape[0] if "nodes" in group else 0
                elements = group["elements"].shape[0] if "elements" in group else 0
                snapshots.append((time, nodes, elements))
    out = ['<?xml version="1.0" ?>\n<Xdmf Version="3.0">\n<Domain>\n',
           '<Grid Name="crater" GridType="Collection" CollectionType="Temporal">\n']
    for i, (time, nodes, elements) in enumerate(snapshots):
        base = f"{h5_path.name}:/fields/{i}/"
        out.append(f'<Grid Name="step{i}" GridType="Uniform">\n<Time Value="{time:g}"/>\n'
                   f'<Topology TopologyType="Hexahedron" NumberOfElements="{elements}">\n')
        out.append(_item(base, "elements", elements, 8, "Int"))
        out.append('</Topology>\n<Geometry GeometryType="XYZ">\n')
        out.append(_item(base, "nodes", nodes, 3, "Float"))
        out.append('</Geometry>\n<Attribute Name="velocity" AttributeType="Vector" Center="Node">\n')
        out.append(_item(base, "velocities", nodes, 3, "Float"))
        out.append("</Attribute>\n")
        for name, kind in _CELL_SCALARS:
            out.append(f'<Attribute Name="{name}" AttributeType="Scalar" Center="Cell">\n')
            out.append(_item(base, name, elements, 0, kind))
            out.append("</Attribute>\n")
        out.append("</Grid>\n")
    out.append("</Grid>\n</Domain>\n</Xdmf>\n")
    xdmf = h5_path.with_suffix(".xdmf")
    temporary = xdmf.with_name(xdmf.name + ".tmp")
    temporary.write_text("".join(out))
    os.replace(temporary, xdmf)
    return xdmf
