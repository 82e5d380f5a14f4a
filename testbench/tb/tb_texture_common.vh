    // ---- What the texture testbenches share (testbench/tb/tb_texture_common.vh; agr splices
    // it into both, the filter's and its AXI4-Stream wrapper's): the filter's parameters, the
    // vector word and the two filter clocks.
    localparam B = `AGR_B;
    localparam C = `AGR_C;
    localparam F = `AGR_F;
    localparam TW = `AGR_TW;
    localparam LAT = `AGR_LAT;
    localparam DEPTH = `AGR_DEPTH;
    // The vector word, low field first: expected_b, expected_a, texels_b, yf_b, xf_b,
    // texels_a, yf_a, xf_a, lod_frac, pair, mode.
    localparam CB = C * B;
    localparam QW = 4 * CB;
    localparam EB0 = 0;
    localparam EA0 = CB;
    localparam QB0 = 2 * CB;
    localparam YB0 = 6 * CB;
    localparam XB0 = YB0 + F;
    localparam QA0 = XB0 + F;
    localparam YA0 = QA0 + QW;
    localparam XA0 = YA0 + F;
    localparam LF0 = XA0 + F;
    localparam PR0 = LF0 + F;
    localparam MD0 = PR0 + 1;
    localparam VW = MD0 + 1;
    // clk_full: 100 MHz; clk_half: 50 MHz, offset so that no edges coincide.
    reg clk_full;
    reg clk_half;
    initial begin
        clk_full = 1'b0;
        clk_half = 1'b0;
        #3;
        forever #10 clk_half = ~clk_half;
    end
    always #5 clk_full = ~clk_full;
    // ---- end of what the texture testbenches share
