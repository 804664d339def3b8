"""The paper's experiments on the simulator: tables 1-3 and the end-to-end demo."""
