// cordic2d_cascade_paper.f: the modules of cordic2d_cascade_paper, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f cordic2d_cascade_paper.f, iverilog -c cordic2d_cascade_paper.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/cordic2d_cascade_paper.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/cordic2d_cascade_paper.v
//   yosys -p 'read_verilog PKG/cordic2d_cascade_paper.v; hierarchy -libdir PKG -top cordic2d_cascade_paper'
cordic2d_cascade_paper_shr.v
cordic2d_cascade_paper_add2.v
cordic2d_cascade_paper_angle.v
cordic2d_cascade_paper_iter.v
cordic2d_cascade_paper_range.v
cordic2d_cascade_paper_shr_z.v
cordic2d_cascade_paper_add2_z.v
cordic2d_cascade_paper_finish.v
cordic2d_cascade_paper_finish_z.v
cordic2d_cascade_paper.v
