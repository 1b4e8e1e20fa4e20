"""Cross-check of urdf-model's chains against Pinocchio's buildReducedModel.

Every chain joint placement, lumped body inertia (mass, COM, inertia about the COM) and
the tip placement must equal Pinocchio's reduced model (all joints off the chain locked
at the neutral configuration). Differences up to the snapping tolerance (1e-9) are
expected where URDFs round pi/2. Run from the workspace root:
    EXAMPLE_ROBOT_DATA_DIR=.../example-robot-data/robots python codegen/urdf/tests/pinocchio_crosscheck.py
"""
import os, subprocess, sys, tempfile
import numpy as np, pinocchio as pin
R=os.environ['EXAMPLE_ROBOT_DATA_DIR'].rstrip('/')+'/'
ROOT=os.path.abspath(os.path.join(os.path.dirname(__file__), '../../..'))
spatial=os.path.join(tempfile.mkdtemp(), 'spatial12.urdf')
open(spatial,'w').write(subprocess.run(['cargo','run','-q','-p','codegen','--','chain-urdf','--dof','12'],capture_output=True,text=True,cwd=ROOT,check=True).stdout)
cases=[(R+'panda_description/urdf/panda.urdf','panda_link0','panda_hand_tcp'),(R+'ur_description/urdf/ur5_robot.urdf','-','tool0'),
       (R+'ur_description/urdf/ur10_robot.urdf','-','tool0'),(R+'kinova_description/robots/kinova.urdf','-','j2s6s200_end_effector'),
       (ROOT+'/models/arm7.urdf','-',None),(spatial,'-',None)]
worst=0
for f,base,tip in cases:
    args=['cargo','run','-q','-p','urdf-model','--example','inspect_urdf','--',f,base]+([tip] if tip else [])+['--raw-axes']
    out=subprocess.run(args,capture_output=True,text=True,cwd=ROOT).stdout
    rows=[l.split(' | ') for l in out.splitlines() if l.startswith('JOINT')]
    tiprow=[l.split(' | ') for l in out.splitlines() if l.startswith('TIP')][0]
    m=pin.buildModelFromUrdf(f)
    chain_names=[r[0].split()[1] for r in rows]
    lock=[m.getJointId(n) for n in m.names[1:] if n not in chain_names]
    if lock: m=pin.buildReducedModel(m,lock,pin.neutral(m))
    err=0
    for r in rows:
        jid=m.getJointId(r[0].split()[1])
        P=m.jointPlacements[jid]; I=m.inertias[jid]
        v=lambda s: np.array([float(x) for x in s.split()])
        err=max(err,abs(v(r[1])-P.translation).max(),abs(v(r[2]).reshape(3,3)-P.rotation).max(),
                abs(float(r[4])-I.mass),abs(v(r[5])-I.lever).max(),abs(v(r[6]).reshape(3,3)-I.inertia).max())
    # tip frame placement relative to last joint
    d=pin.Data(m); q=pin.neutral(m); pin.forwardKinematics(m,d,q); pin.updateFramePlacements(m,d)
    tname=tiprow[0].split()[1]; fid=m.getFrameId(tname)
    T=d.oMi[m.njoints-1].inverse()*d.oMf[fid]
    v=lambda s: np.array([float(x) for x in s.split()])
    err=max(err,abs(v(tiprow[1])-T.translation).max(),abs(v(tiprow[2]).reshape(3,3)-T.rotation).max())
    print(f.split('/')[-1], 'dof', len(rows), 'max abs diff', err)
    worst=max(worst,err)
sys.exit(0 if worst < 1e-9 else 1)
