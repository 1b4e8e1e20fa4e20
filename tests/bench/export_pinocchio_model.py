"""Write Pinocchio's model of a URDF as plain text for tests/bench/pinocchio_side_by_side.cpp.

The PyPI `pin` package ships no urdfdom headers, so the C++ timing program cannot parse
URDFs itself: this builds the model with Pinocchio's own parser (the chain BASE → TIP
with the other joints locked, or the whole tree) and writes every joint (parent, type,
axis, placement, inertia) and the requested frames, which the C++ side rebuilds exactly.

    python export_pinocchio_model.py URDF OUT chain TIP
    python export_pinocchio_model.py URDF OUT tree FRAME...
"""

import sys

import numpy as np
import pinocchio as pin


def main() -> None:
    urdf, out, mode, *names = sys.argv[1:]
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
        axis = getattr(joint, "axis", np.zeros(3)) if "Unaligned" in kind else np.zeros(3)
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
                               *map(repr, frame.placement.rotation.flatten()),
                               *map(repr, frame.placement.translation)]))
    with open(out, "w") as file:
        file.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
