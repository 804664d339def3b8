# Inspire RH56DFTP tactile layout: 17 patches, 1062 taxels (research hardware.md §1.3).
# The tactile vector is these patches in this order (= Modbus address order), each patch in its storage order.
# Loaded and validated by lerobot_unitachand.tactile.inspire_layout; placed on the links by
# lerobot_unitachand.kinematics.inspire.InspireHandModel.taxels().
#
# name / dds_name  our name / Unitree DDS name
# address          byte address of the patch's first register (addressing is by byte: next = address + 2 n)
# rows, cols       grid shape (rows × cols = n registers, one 12-bit value each)
# storage          row_major: register k is (row k // cols, col k % cols); column_major: (row k % rows, col k // rows)
# link, face       where the grid lies on our model (kinematics/inspire_params.py): "palmar" is the link box's +z
#                  face (the pad side), "tip" its +y end cap
# centre_offset    grid centre minus face centre, link axes, metres (nothing along the face normal)
# pitch            [row pitch, col pitch], metres; each taxel is one row pitch × col pitch cell
# row_axis         signed link axis along which the row index grows; col_axis likewise for the column index.
#                  "-y" / "+x" on a palmar face reads like an image of the palm side, fingers up: row 0 distal,
#                  column 0 ulnar.
# The placements are our estimates, not vendor data; the orientation (the palm's especially) is to be calibrated.

value_range: [0, 4095]
byte_order: big

patches:
  - {name: pinky_tip, dds_name: fingerone_tip_touch, address: 3000, rows: 3, cols: 3, storage: row_major,
     link: pinky_intermediate, face: tip, centre_offset: [0, 0, 0], pitch: [0.002, 0.002], row_axis: "+z", col_axis: "+x"}
  - {name: pinky_nail, dds_name: fingerone_top_touch, address: 3018, rows: 12, cols: 8, storage: row_major,
     link: pinky_intermediate, face: palmar, centre_offset: [0, 0.005, 0], pitch: [0.002, 0.0016], row_axis: "-y", col_axis: "+x"}
  - {name: pinky_pad, dds_name: fingerone_palm_touch, address: 3210, rows: 10, cols: 8, storage: row_major,
     link: pinky_proximal, face: palmar, centre_offset: [0, 0, 0], pitch: [0.002, 0.0016], row_axis: "-y", col_axis: "+x"}

  - {name: ring_tip, dds_name: fingertwo_tip_touch, address: 3370, rows: 3, cols: 3, storage: row_major,
     link: ring_intermediate, face: tip, centre_offset: [0, 0, 0], pitch: [0.002, 0.002], row_axis: "+z", col_axis: "+x"}
  - {name: ring_nail, dds_name: fingertwo_top_touch, address: 3388, rows: 12, cols: 8, storage: row_major,
     link: ring_intermediate, face: palmar, centre_offset: [0, 0.009, 0], pitch: [0.002, 0.0016], row_axis: "-y", col_axis: "+x"}
  - {name: ring_pad, dds_name: fingertwo_palm_touch, address: 3580, rows: 10, cols: 8, storage: row_major,
     link: ring_proximal, face: palmar, centre_offset: [0, 0, 0], pitch: [0.002, 0.0016], row_axis: "-y", col_axis: "+x"}

  - {name: middle_tip, dds_name: fingerthree_tip_touch, address: 3740, rows: 3, cols: 3, storage: row_major,
     link: middle_intermediate, face: tip, centre_offset: [0, 0, 0], pitch: [0.002, 0.002], row_axis: "+z", col_axis: "+x"}
  - {name: middle_nail, dds_name: fingerthree_top_touch, address: 3758, rows: 12, cols: 8, storage: row_major,
     link: middle_intermediate, face: palmar, centre_offset: [0, 0.0105, 0], pitch: [0.002, 0.0016], row_axis: "-y", col_axis: "+x"}
  - {name: middle_pad, dds_name: fingerthree_palm_touch, address: 3950, rows: 10, cols: 8, storage: row_major,
     link: middle_proximal, face: palmar, centre_offset: [0, 0, 0], pitch: [0.002, 0.0016], row_axis: "-y", col_axis: "+x"}

  - {name: index_tip, dds_name: fingerfour_tip_touch, address: 4110, rows: 3, cols: 3, storage: row_major,
     link: index_intermediate, face: tip, centre_offset: [0, 0, 0], pitch: [0.002, 0.002], row_axis: "+z", col_axis: "+x"}
  - {name: index_nail, dds_name: fingerfour_top_touch, address: 4128, rows: 12, cols: 8, storage: row_major,
     link: index_intermediate, face: palmar, centre_offset: [0, 0.009, 0], pitch: [0.002, 0.0016], row_axis: "-y", col_axis: "+x"}
  - {name: index_pad, dds_name: fingerfour_palm_touch, address: 4320, rows: 10, cols: 8, storage: row_major,
     link: index_proximal, face: palmar, centre_offset: [0, 0, 0], pitch: [0.002, 0.0016], row_axis: "-y", col_axis: "+x"}

  - {name: thumb_tip, dds_name: fingerfive_tip_touch, address: 4480, rows: 3, cols: 3, storage: row_major,
     link: thumb_distal, face: tip, centre_offset: [0, 0, 0], pitch: [0.002, 0.002], row_axis: "+z", col_axis: "+x"}
  - {name: thumb_nail, dds_name: fingerfive_top_touch, address: 4498, rows: 12, cols: 8, storage: row_major,
     link: thumb_distal, face: palmar, centre_offset: [0, 0.0025, 0], pitch: [0.002, 0.0016], row_axis: "-y", col_axis: "+x"}
  - {name: thumb_middle, dds_name: fingerfive_middle_touch, address: 4690, rows: 3, cols: 3, storage: row_major,
     link: thumb_intermediate, face: palmar, centre_offset: [0, 0, 0], pitch: [0.002, 0.002], row_axis: "-y", col_axis: "+x"}
  - {name: thumb_pad, dds_name: fingerfive_palm_touch, address: 4708, rows: 12, cols: 8, storage: row_major,
     link: thumb_proximal, face: palmar, centre_offset: [0, 0.003, 0], pitch: [0.002, 0.0016], row_axis: "-y", col_axis: "+x"}

  # TechShare reads the palm as reshape(cols, rows).T (data fills column by column); Unitree's SDK calls it 14×8.
  - {name: palm, dds_name: palm_touch, address: 4900, rows: 8, cols: 14, storage: column_major,
     link: hand_base, face: palmar, centre_offset: [0, 0.030, 0], pitch: [0.004, 0.004], row_axis: "-y", col_axis: "+x"}
