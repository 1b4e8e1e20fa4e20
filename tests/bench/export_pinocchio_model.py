"""Write Pinocchio's model of a URDF as plain text for tests/bench/pinocchio_side_by_side.cpp.

The PyPI `pin` package ships no urdfdom headers, so the C++ timing program cannot parse
URDFs itself: this builds the model with Pinocchio's own parser (the chain BASE → TIP
with the other joints locked, or the whole tree) and writes every joint (parent, type,
axis, placement, inertia) and the requested frames, which the C++ side rebuilds exactly.

    python export_pinocchio_model.py URDF OUT chain TIP [--crate DIR]
    python export_pinocchio_model.py URDF OUT tree FRAME... [--crate DIR]

With --crate, the generated crate's JOINT_NAMES give an `order` line: for each generated
joint, the index of the same-named joint in Pinocchio's velocity vector (the timing
program compares the two sides on the same states through it).
"""

import re
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin


def main() -> None:
    urdf, out, mode, *names = sys.argv[1:]
    crate = None
    if "--crate" in names:
        at = names.index("--crate")
        crate = Path(names[at + 1])
        del names[at:at + 2]
    model = pin.buildModelFromUrdf(urdf)
    frames = names
    if mode == "chain":
        tip = model.getFrameId(names[0], pin.FrameType.BODY)
        support = set(model.supports[model.frames[tip].parentJoint])
        locked = [j for j in range(1, model.njoints) if j not in support]
        model = pin.buildReducedModel(model, locked, pin.neutral(model))
    lines = []
    for j in range(1, model.njoints):
        joint = model.joints[j]
        kind = joint.shortname()
        # The generic JointModel has no `axis`: the concrete joint (extract()) has.
        axis = joint.extract().axis if "Unaligned" in kind else np.zeros(3)
        placement = model.jointPlacements[j]
        inertia = model.inertias[j]
        moments = inertia.inertia
        values = [model.parents[j], kind, *axis, *placement.rotation.flatten(), *placement.translation,
                  inertia.mass, *inertia.lever, moments[0, 0], moments[0, 1], moments[1, 1],
                  moments[0, 2], moments[1, 2], moments[2, 2]]
        lines.append("joint " + " ".join(repr(float(v)) if not isinstance(v, str) else v for v in values))
    for name in frames:
        frame = model.frames[model.getFrameId(name, pin.FrameType.BODY)]
        lines.append(" ".join(["frame", name, str(frame.parentJoint),
                               *(repr(float(v)) for v in frame.placement.rotation.flatten()),
                               *(repr(float(v)) for v in frame.placement.translation)]))
    if crate is not None:
        source = "\n".join(p.read_text() for p in sorted((crate / "src").glob("*.rs")))
        listed = re.search(r"JOINT_NAMES\s*:\s*\[&(?:'static\s+)?str;\s*\w+\]\s*=\s*\[(.*?)\]", source, re.S)
        generated = re.findall(r'"((?:[^"\\]|\\.)*)"', listed.group(1))
        index = {model.names[j]: model.idx_vs[j] for j in range(1, model.njoints)}
        lines.append("order " + " ".join(str(index[name]) for name in generated))
    with open(out, "w") as file:
        file.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
