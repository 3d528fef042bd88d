import numpy as np
exec(open('seed003_check.py').read().split('for bE')[0])
def sweep(fem, mb):
    P=[];hip=[];knee=[]
    for phi in np.linspace(0,2*np.pi,721):
        try:
            s=solve(phi,False,True,False,fem=np.radians(fem),msign=1)
        except Exception: return None
        if s is None: return None
        # M with bend mb
        I,H=s['I'],s['H']; M=I+260*rot((H-I)/430,np.radians(mb))
        P.append(M); th6=ang(s['G']-F); th7=ang(s['I']-s['H']); hip.append(th6); knee.append(th7-th6)
    P=np.array(P); return np.ptp(P[:,0]),np.ptp(P[:,1]),np.degrees(np.ptp(np.unwrap(hip))),np.degrees(np.ptp(np.unwrap(knee)))
def ang(v): return np.arctan2(v[1],v[0])
for fem in [0,180,60]:
    for mb in [0,180,15]:
        try: print(fem,mb,sweep(fem,mb))
        except TypeError as e: print(fem,mb,'no assembly')
