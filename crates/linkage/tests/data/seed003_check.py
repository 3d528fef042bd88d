import numpy as np
def dyad(P1,P2,l1,l2,left):
    d=P2-P1; L=np.linalg.norm(d); a=(l1**2-l2**2+L**2)/(2*L); h2=l1**2-a**2
    if h2<0: return None
    h=np.sqrt(h2); u=d/L; n=np.array([-u[1],u[0]])
    return P1+a*u+(h if left else -h)*n
def rot(v,ang):
    c,s=np.cos(ang),np.sin(ang); return np.array([c*v[0]-s*v[1], s*v[0]+c*v[1]])
A=np.array([0,0.]);D=np.array([-73.5,-42.]);F=np.array([-270,421.])
def solve(phi,bE,bG,bI,fem=np.radians(60),msign=1):
    B=A+25*np.array([np.cos(phi),np.sin(phi)])
    E=dyad(B,D,80,100,bE)
    C=B+180*(E-B)/80
    G=dyad(C,F,270,90,bG)
    H=F+430*rot((G-F)/90,fem)
    I=dyad(C,H,330,430,bI)
    M=I+260*rot((H-I)/430,msign*np.radians(15))
    return dict(B=B,E=E,C=C,G=G,H=H,I=I,M=M)
for bE in [True,False]:
  B=np.array([25,0.]);E=dyad(B,D,80,100,bE);C=B+180*(E-B)/80;print(bE,E,C,np.linalg.norm(C-F))

def ang(v): return np.arctan2(v[1],v[0])
for msign in [1,-1]:
  P=[];hip=[];knee=[]
  s0=solve(0,False,True,False,msign=msign)
  for phi in np.linspace(0,2*np.pi,3601):
    s=solve(phi,False,True,False,msign=msign)
    P.append(s['M']); th6=ang(s['G']-F); th7=ang(s['I']-s['H'])
    hip.append(th6); knee.append(th7-th6)
  P=np.array(P);hip=np.unwrap(hip);knee=np.unwrap(knee)
  hip=-(hip-hip[0]);knee=-(knee-knee[0])
  print(msign, s0['M'], s0['G'], s0['H'], s0['I'], np.ptp(P[:,0]),np.ptp(P[:,1]), np.degrees([hip.min(),hip.max(),knee.min(),knee.max()]))
