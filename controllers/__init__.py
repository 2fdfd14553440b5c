"""Controllers for Finger Flow (installed as ``fingerflow.controllers``): the QP differential
IK of the hand twist, the paper's pseudo-inverse (Eq. (22)), the PBVS and open-loop FF
baselines (Sec. 6.4.1), grasp confirmation, pouring and placing (App. D.2) and the grasp
sequence that ties them."""
