    // ---- The rotation cores' vector word (testbench/tb/tb_cordic_word.vh; agr splices it
    // into the CORDIC's and the cascade's testbench and into their AXI4-Stream wrappers'):
    // {theta, phi, iters, x, y, z}, or {theta, phi, x, y, z} with AGR_NO_ITERS (the
    // cascade), and the vectors read.
    localparam A = `AGR_A;
`ifdef AGR_NO_ITERS
    localparam IB = 0;
`else
    localparam IB = `AGR_IB;
`endif
    localparam W = `AGR_W;
    localparam DEPTH = `AGR_DEPTH;
    localparam VW = 2 * A + IB + 3 * W;
    reg [VW-1:0] mem [0:DEPTH];
    // ---- end of the rotation cores' vector word
