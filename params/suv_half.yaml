# A second car, not in the paper: a heavier SUV / light-van half-vehicle with the same layout as
# Fig. 1(a) (engine on the front body, a three-mass flexible body, two axles), for trying every
# command on a vehicle that is not the paper's (issue 16; paper_notes.md, A25). Its numbers are
# round engineering values, not measurements of a real car; each is justified against Table 2:
# * body and wheel masses about 1.5 x the paper's (a 2.2 t SUV against a 1.5 t sedan, split per
#   half-vehicle): a longer body (330 + 420 + 360 kg), a heavier front wheel + axle (60 kg) and a
#   rigid rear axle (95 kg); the powertrain twice the paper's (250 kg: a 3 l diesel with its gearbox
#   and transfer case, about 500 kg, half on this half-vehicle), on mounts scaled only by 1.5, so it
#   sits softer than the paper's (k_r / m 1.8 against 2.4 N/mm per kg) and its engine bounce is
#   near 7 Hz, below the 10 Hz force: there the mount deflection grows with the mount's damping,
#   the case the nominal amplitude's search must handle (tests/test_own_vehicle.py);
# * suspensions stiffer in proportion, so that the body bounce stays near 1.1-1.2 Hz as in most
#   cars (k23 = 35 N/mm, k56 = 45 N/mm, the rear stiffer for the payload), with dampers of
#   300 / 350 N-s/m;
# * tyres of an SUV's larger size and load (280 / 300 N/mm, 60 N-s/m), so the wheel hops stay
#   near 10-12 Hz;
# * body flexures 1.5 x the paper's (a ladder-frame or stiffer monocoque: 3,000 / 2,700 N/mm)
#   with the paper's damping scaled alike (110 N-s/m);
# * stations 0, 1.5 and 3.0 m (a 3.0 m wheelbase against the 2.8 m assumed for the paper, A3).
name: Example SUV half-vehicle (not in the paper)
source: params/suv_half.yaml header; paper_notes.md A25
masses:
  engine:       {label: Powertrain,    role: engine, mass: 250 kg, position: 0.0 m}
  front_body:   {label: Front body,    role: body,   mass: 330 kg, position: 0.0 m}
  front_wheel:  {label: Front wheel + axle, role: wheel, mass: 60 kg, position: 0.0 m}
  center_body:  {label: Center body,   role: body,   mass: 420 kg, position: 1.5 m}
  rear_body:    {label: Rear body,     role: body,   mass: 360 kg, position: 3.0 m}
  rear_wheel:   {label: Rear axle,     role: wheel,  mass: 95 kg, position: 3.0 m}
connections:
  front_suspension: {symbol: k23, between: [front_body, front_wheel], stiffness: 35 N/mm,    damping: 300 N-s/m}
  front_tire:       {symbol: k3,  between: [front_wheel, ground],     stiffness: 280 N/mm,   damping: 60 N-s/m}
  front_flexure:    {symbol: k24, between: [front_body, center_body], stiffness: "3,000 N/mm", damping: 110 N-s/m}
  rear_flexure:     {symbol: k45, between: [center_body, rear_body],  stiffness: "2,700 N/mm", damping: 110 N-s/m}
  rear_suspension:  {symbol: k56, between: [rear_body, rear_wheel],   stiffness: 45 N/mm,    damping: 350 N-s/m}
  rear_tire:        {symbol: k6,  between: [rear_wheel, ground],      stiffness: 300 N/mm,   damping: 60 N-s/m}
mount_slot: {engine: engine, body: front_body}
