# Reference timing for docs/performance.md "Planar linkage": the seed 003 leg positions (point M)
# for 3600 crank angles, vectorised NumPy, the same closed-form dyads as crates/linkage.
# Run: /work/venv/bin/python crates/linkage/benches/numpy_leg_positions.py
import numpy as np, timeit
def dyad(P1,P2,l1,l2,left):
    d=P2-P1; L=np.hypot(d[...,0],d[...,1]); a=(l1**2-l2**2+L**2)/(2*L); h=np.sqrt(l1**2-a**2)
    u=d/L[...,None]; n=np.stack([-u[...,1],u[...,0]],-1)
    return P1+a[...,None]*u+(h if left else -h)[...,None]*n
def rot(v,ang):
    c,s=np.cos(ang),np.sin(ang); return np.stack([c*v[...,0]-s*v[...,1], s*v[...,0]+c*v[...,1]],-1)
A=np.zeros(2);D=np.array([-73.5,-42.]);F=np.array([-270,421.])
def leg(phi):
    B=A+25*np.stack([np.cos(phi),np.sin(phi)],-1)
    E=dyad(B,D,80,100,False); C=B+180/80*(E-B)
    G=dyad(C,F,270,90,True); H=F+430/90*rot(G-F,np.radians(60))
    I=dyad(C,H,330,430,False); M=I+260/430*rot(H-I,np.radians(15))
    return M
phi=np.linspace(0,2*np.pi,3600,endpoint=False)
M=leg(phi); print("stroke", np.ptp(M[:,0]), np.ptp(M[:,1]))
t=timeit.repeat(lambda: leg(phi), number=200, repeat=5); print("numpy positions, 3600 angles: %.1f us (min of 5x200)" % (min(t)/200*1e6))
