// Self-checking testbench of the iterative 3D CORDIC (agr). Same vector file as the pipelined
// testbench (+VECTORS=<path>; word 0 the count, then {theta, phi, iters, x, y, z}). Starts a
// vector whenever busy is low, with pseudo-random clock-enable stalls unless +nostall, checks
// every result at done and the cycles it took (iters - R + 1 enabled edges from start to done,
// iters clamped to R..N), prints the first mismatches decoded and `PASS <n> vectors`, or
// `FAIL ...` with a non-zero exit. +trace dumps a VCD (+TRACE_FILE=<path>).
// Defines: AGR_DUT, AGR_A, AGR_IB, AGR_W, AGR_R, AGR_N, AGR_DEPTH.
`timescale 1ns / 1ps
`default_nettype none
module tb;
    localparam A = `AGR_A;
    localparam IB = `AGR_IB;
    localparam W = `AGR_W;
    localparam R = `AGR_R;
    localparam N = `AGR_N;
    localparam DEPTH = `AGR_DEPTH;
    localparam VW = 2 * A + IB + 3 * W;
    localparam real PI = 3.14159265358979323846;

    reg [VW-1:0] mem [0:DEPTH];
    reg clk;
    reg rst;
    reg ce;
    reg start;
    reg [A-1:0] theta;
    reg [A-1:0] phi;
    reg [IB-1:0] iters;
    wire busy;
    wire done;
    wire [W-1:0] x;
    wire [W-1:0] y;
    wire [W-1:0] z;

    `AGR_DUT dut (.clk(clk), .rst(rst), .ce(ce), .start(start), .theta(theta), .phi(phi),
                  .iters(iters), .busy(busy), .done(done), .x(x), .y(y), .z(z));

    reg [2047:0] path;
    reg [2047:0] trace_file;
    integer count, sent, got, errors, tick, cycles, tstart, want, eff;
    reg stall, last_ce, last_start;
    reg [31:0] lfsr;
    reg [VW-1:0] e;

    function real angle(input [A-1:0] raw);
        angle = $itor($signed(raw)) * PI / (2.0 ** (A - 1));
    endfunction

    initial begin
        clk = 1'b0;
        rst = 1'b1;
        ce = 1'b0;
        start = 1'b0;
        theta = {A{1'b0}};
        phi = {A{1'b0}};
        iters = {IB{1'b0}};
        sent = 0;
        got = 0;
        errors = 0;
        tick = 0;
        cycles = 0;
        tstart = 0;
        last_ce = 1'b0;
        last_start = 1'b0;
        lfsr = 32'h1;
        if (!$value$plusargs("VECTORS=%s", path)) begin
            $display("FAIL no +VECTORS=<file> given");
            $fatal(1);
        end
        stall = !$test$plusargs("nostall");
        $readmemh(path, mem);
        count = mem[0][31:0];
        if (count > DEPTH) begin
            $display("FAIL %0d vectors, more than the depth %0d", count, DEPTH);
            $fatal(1);
        end
        if ($test$plusargs("trace")) begin
            if (!$value$plusargs("TRACE_FILE=%s", trace_file)) trace_file = "trace.vcd";
            $dumpfile(trace_file);
            $dumpvars(0, tb);
        end
        #12 rst = 1'b0;
    end

    always #5 clk = ~clk;

    always @(negedge clk) begin
        if (!rst) begin
            cycles = cycles + 1;
            if (last_ce) begin
                tick = tick + 1;
                if (last_start) begin
                    tstart = tick;
                    sent = sent + 1;
                end
                if (done) begin
                    e = mem[got + 1];
                    eff = e[3*W+IB-1:3*W];
                    if (eff < R) eff = R;
                    if (eff > N) eff = N;
                    want = eff - R + 1;
                    if (x !== e[3*W-1:2*W] || y !== e[2*W-1:W] || z !== e[W-1:0] || tick - tstart != want) begin
                        errors = errors + 1;
                        if (errors <= 10)
                            $display("MISMATCH vector %0d: theta=%0d (%f rad) phi=%0d (%f rad) iters=%0d expected (%0d, %0d, %0d) got (%0d, %0d, %0d) in %0d cycles (expected %0d)",
                                got, $signed(e[VW-1:VW-A]), angle(e[VW-1:VW-A]), $signed(e[VW-A-1:VW-2*A]), angle(e[VW-A-1:VW-2*A]),
                                e[3*W+IB-1:3*W], $signed(e[3*W-1:2*W]), $signed(e[2*W-1:W]), $signed(e[W-1:0]),
                                $signed(x), $signed(y), $signed(z), tick - tstart + 1, want + 1);
                    end
                    got = got + 1;
                end
            end
            if (got == count) begin
                if (errors == 0) begin
                    $display("PASS %0d vectors", count);
                    $finish;
                end else begin
                    $display("FAIL %0d mismatches in %0d vectors", errors, count);
                    $fatal(1);
                end
            end
            if (cycles > 2 * (N + 3) * (count + 1) + 100) begin
                $display("FAIL timeout: %0d of %0d results after %0d cycles", got, count, cycles);
                $fatal(1);
            end
            lfsr = {lfsr[30:0], lfsr[31] ^ lfsr[21] ^ lfsr[1] ^ lfsr[0]};
            ce = stall ? (lfsr[3:0] != 4'd0) : 1'b1;
            start = !busy && (sent < count) && (sent == got);
            if (start) begin
                e = mem[sent + 1];
                theta = e[VW-1:VW-A];
                phi = e[VW-A-1:VW-2*A];
                iters = e[3*W+IB-1:3*W];
            end
            last_ce = ce;
            last_start = start && ce;
        end
    end
endmodule
`default_nettype wire
