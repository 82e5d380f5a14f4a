    // ---- What the clock-enable testbenches of the rotation cores share
    // (testbench/tb/tb_ce_common.vh; agr splices it into the CORDIC's and the interpolator's):
    // the clock, reset and clock enable, the reset check before the vectors, and the random
    // clock-enable stalls.
    reg clk;
    reg rst;
    reg ce;
    // warm: the reset check before the vectors (the checker waits).
    reg warm;
    // ce as the last rising edge saw it.
    reg last_ce;
    always #5 clk = ~clk;
    // The start of a run: the clock low, in reset, not enabled; then as every testbench
    // starts (agr_begin).
    task agr_ce_begin;
        begin
            clk = 1'b0;
            rst = 1'b1;
            ce = 1'b0;
            last_ce = 1'b0;
            agr_begin;
        end
    endtask
    // The reset check is over: the checker starts, and reset falls 2 ns later.
    task agr_ce_release;
        begin
            warm = 1'b0;
            #2 rst = 1'b0;
        end
    endtask
    // Whether the checker runs: out of reset and past the reset check.
    function agr_ce_checking(input unused);
        agr_ce_checking = !rst && !warm;
    endfunction
    // ce for the next clock: low on one clock in 16 at random, unless +nostall.
    task agr_ce_next;
        begin
            agr_lfsr_step;
            ce = stall ? (lfsr[3:0] != 4'd0) : 1'b1;
        end
    endtask
    // ---- end of what the clock-enable testbenches share
