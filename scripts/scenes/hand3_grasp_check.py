"""Scripted top grasps on scenes/hand3_tactile_v1.xml with Python `mujoco`: a check of the
scene's geometry and grip, and the prototype of closedloop-tactile's grasp trials (thesis
Sec. 4.5.1): approach above the object's bowl with noise (std 1 cm in x, y, z, 10 deg roll
and pitch, 60 deg yaw, all scaled by NOISE), close the fingers with constant torque (the
force grip), lift 0.65 s, shake 2 s (±3 cm, ±15 deg, sinusoids of period 0.5 s), and
report whether the object is still in the hand.

Usage: .venv/bin/python scripts/scenes/hand3_grasp_check.py OBJECT [SEED] [NOISE] [BALL_TOP]
The palm's underside stops 4.5 cm above the object's top, as closedloop_tactile::hand's
TrialConfig does (whose Rust trials, `closedloop tactile collect`, are the measured ones).
"""
import mujoco, numpy as np, sys
m=mujoco.MjModel.from_xml_path(str(__import__('pathlib').Path(__file__).resolve().parents[2] / 'scenes' / 'hand3_tactile_v1.xml'))
d=mujoco.MjData(m)
obj=sys.argv[1] if len(sys.argv)>1 else 'cylinder'
bx={'cylinder':0.0,'box':0.45,'ball':0.9,'novel':1.35}[obj]
top={'cylinder':0.14,'box':0.12,'ball':float(sys.argv[4]) if len(sys.argv)>4 else 0.10,'novel':0.1}[obj]
rng=np.random.default_rng(int(sys.argv[2]) if len(sys.argv)>2 else 0)
noise=float(sys.argv[3]) if len(sys.argv)>3 else 0.0
def act(name): return m.actuator(name).id
def run(t, ctrl):
    n=int(t/m.opt.timestep)
    for i in range(n):
        for k,v in ctrl.items(): d.ctrl[act(k)]=v(i/n) if callable(v) else v
        mujoco.mj_step(m,d)
dx,dy,dz=(rng.normal(0,0.01,3)*noise)
yaw=rng.normal(0,np.radians(60))*noise; pitch=rng.normal(0,np.radians(10))*noise; roll=rng.normal(0,np.radians(10))*noise
z_grasp=top+0.045 - 0.41 + dz
base=dict(mx=bx+dx,my=dy,myaw=yaw,mpitch=pitch,mroll=roll,spread=0.0,f1=-0.3,f2=-0.3,f3=-0.3)
run(0.6, dict(base, mz=0.0))
run(0.8, dict(base, mz=lambda s: z_grasp*s))
sens=lambda: np.array([d.sensor(f'{f}_e{e}').data[0] for f in ['f1','f2','f3'] for e in range(1,20)])
run(0.6, dict(base, mz=z_grasp, f1=1, f2=1, f3=1))
print('tactile before lift: active pads', (sens()>1e-3).sum(), 'sum', sens().sum().round(2), 'per finger', [ (sens()[i*19:(i+1)*19]>1e-3).sum() for i in range(3)])
g=dict(base, f1=1,f2=1,f3=1)
run(0.65, dict(g, mz=lambda s: z_grasp+(0.0-z_grasp)*s))
print('after lift obj z', d.body(obj).xpos.round(3), 'ft', d.sensor('wrist_force').data.round(2))
w=2*np.pi/0.5
run(2.0, dict(g, mz=lambda s: 0.03*np.sin(w*2.0*s), mx=lambda s: bx+dx+0.03*np.sin(w*2.0*s+1), my=lambda s: dy+0.03*np.sin(w*2.0*s+2),
              mroll=lambda s: roll+0.26*np.sin(w*2.0*s+0.5), mpitch=lambda s: pitch+0.26*np.sin(w*2.0*s+1.5)))
run(0.5, dict(g, mz=0.0))
print(obj, 'after shake obj z', d.body(obj).xpos.round(3), 'held' if d.body(obj).xpos[2]>0.2 else 'DROPPED')
