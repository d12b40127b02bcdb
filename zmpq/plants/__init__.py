"""Simulated plants behind one interface: Pinocchio rigid contacts and MuJoCo."""
