# Half-vehicle of He & Singh (2007), Fig. 1(a) and Table 2, in the paper's own units.
# Mass numbering follows Table 2 and the element subscripts (k23, k24, k45, k56): 1 engine,
# 2 front body, 3 front wheel, 4 center body, 5 rear body, 6 rear wheel. See paper_notes.md.
# `position` is the longitudinal station; the paper gives none. It is used only to draw the
# vehicle, to order body masses front to rear and to tell front from rear wheel hop when a mode
# is labelled (paper_notes.md, A3).
name: He & Singh (2007) half-vehicle
source: Table 2
masses:
  engine:       {label: Powertrain,    role: engine, mass: 125 kg, position: 0.0 m}
  front_body:   {label: Front body,    role: body,   mass: 220 kg, position: 0.0 m}
  front_wheel:  {label: Front wheel + axle, role: wheel, mass: 45 kg, position: 0.0 m}
  center_body:  {label: Center body,   role: body,   mass: 270 kg, position: 1.4 m}
  rear_body:    {label: Rear body,     role: body,   mass: 240 kg, position: 2.8 m}
  rear_wheel:   {label: Rear wheel + axle, role: wheel, mass: 75 kg, position: 2.8 m}
connections:
  front_suspension: {symbol: k23, between: [front_body, front_wheel], stiffness: 22 N/mm,    damping: 200 N-s/m}
  front_tire:       {symbol: k3,  between: [front_wheel, ground],     stiffness: 200 N/mm,   damping: 40 N-s/m}
  front_flexure:    {symbol: k24, between: [front_body, center_body], stiffness: "2,000 N/mm", damping: 75 N-s/m}
  rear_flexure:     {symbol: k45, between: [center_body, rear_body],  stiffness: "1,800 N/mm", damping: 75 N-s/m}
  rear_suspension:  {symbol: k56, between: [rear_body, rear_wheel],   stiffness: 26 N/mm,    damping: 200 N-s/m}
  rear_tire:        {symbol: k6,  between: [rear_wheel, ground],      stiffness: 200 N/mm,   damping: 40 N-s/m}
# The powertrain (PT) mount sub-system plugs in between these two masses.
mount_slot: {engine: engine, body: front_body}
