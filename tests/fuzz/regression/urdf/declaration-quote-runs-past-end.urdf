<?xml version="1.©©©©©?>
<!-- Malfÿ01" i
